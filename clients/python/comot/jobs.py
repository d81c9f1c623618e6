"""Long-running work on the server (JobService): library growth and background rebuilds."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from datetime import datetime, timezone
from typing import Iterator

import grpc

from comot.connection import Connection
from comot.platforms import BehaviourCounts
from comot.retry import pause_before_retry
from comot.v1 import jobs_pb2, jobs_pb2_grpc


class JobState(enum.Enum):
    """QUEUED → RUNNING → SUCCEEDED, FAILED, CANCELLED (by a client) or INTERRUPTED (the server stopped)."""

    QUEUED = jobs_pb2.Job.QUEUED
    RUNNING = jobs_pb2.Job.RUNNING
    SUCCEEDED = jobs_pb2.Job.SUCCEEDED
    FAILED = jobs_pb2.Job.FAILED
    CANCELLED = jobs_pb2.Job.CANCELLED
    INTERRUPTED = jobs_pb2.Job.INTERRUPTED

    @property
    def terminal(self) -> bool:
        """Whether the job has ended."""
        return self in (JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED, JobState.INTERRUPTED)


@dataclass(frozen=True)
class Job:
    """A job and how far it has got.

    Attributes:
        id: server-assigned, opaque.
        kind: "GROW_LIBRARY" or "REBUILD_LIBRARY".
        platform: the platform it works on.
        state: where it is in its life.
        progress: fraction done, 1 once SUCCEEDED.
        message: what it is doing now; for FAILED, why it failed.
        updated_at: when any field last changed.
        library_version: the last library version it built, if any.
        steps: growth steps completed.
        counts: the platform's behaviour counts when it ended (or now).
        stop: why growth stopped ("balanced", "rejections", "iteration cap"); empty until it ends.
    """

    id: str
    kind: str
    platform: str
    state: JobState
    progress: float
    message: str
    updated_at: datetime
    library_version: int | None
    steps: int
    counts: BehaviourCounts
    stop: str

    @classmethod
    def from_proto(cls, message: jobs_pb2.Job) -> Job:
        result = message.result
        return cls(
            id=message.id,
            kind=jobs_pb2.Job.Kind.Name(message.kind),
            platform=message.platform,
            state=JobState(message.state),
            progress=message.progress,
            message=message.message,
            updated_at=message.updated_at.ToDatetime(tzinfo=timezone.utc),
            library_version=result.library_version if result.HasField("library_version") else None,
            steps=result.steps,
            counts=BehaviourCounts.from_proto(result.counts),
            stop=result.stop,
        )


class JobsApi:
    """``client.jobs``: look at and follow jobs."""

    def __init__(self, connection: Connection) -> None:
        self._connection = connection
        self._stub = jobs_pb2_grpc.JobServiceStub(connection.channel)

    def get(self, job_id: str) -> Job:
        """The job now; NotFound when unknown."""
        request = jobs_pb2.GetJobRequest(job_id=job_id)
        return Job.from_proto(self._connection.unary(self._stub.GetJob, request, "GetJob", idempotent=True))

    def watch(self, job_id: str) -> Iterator[Job]:
        """The job now, then again on every change, ending after a terminal state.

        Watching is a read: when the stream breaks with UNAVAILABLE it is opened again (with the
        retry policy's backoff, renewed by every update received) and continues from the job's state
        then, so an update may repeat but the terminal state is not missed.
        """
        request = jobs_pb2.WatchJobRequest(job_id=job_id)
        backoffs = self._connection.retry.backoffs()
        while True:
            stream = self._stub.WatchJob(
                request, metadata=self._connection.metadata, timeout=self._connection.stream_timeout
            )
            try:
                for message in stream:
                    backoffs = self._connection.retry.backoffs()
                    job = Job.from_proto(message)
                    yield job
                    if job.state.terminal:
                        return
                return
            except grpc.RpcError as error:
                pause_before_retry(error, backoffs, "WatchJob")
            finally:
                stream.cancel()  # the caller may stop iterating early
