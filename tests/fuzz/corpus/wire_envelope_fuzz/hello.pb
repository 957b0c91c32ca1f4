
h1 *policy*astar