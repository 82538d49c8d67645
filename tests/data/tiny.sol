Route #1: 4 1 2
Route #2: 3
Cost 31.7
