add_subdirectory(comotctl)
