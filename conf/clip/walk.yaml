path: clips/walk.txt
