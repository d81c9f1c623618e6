
laptop-1
spherobolt 