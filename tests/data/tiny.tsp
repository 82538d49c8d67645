NAME : tiny5
COMMENT : hand-made: a convex pentagon, so the tour 1-2-3-4-5 is optimal (48)
TYPE : TSP
DIMENSION : 5
EDGE_WEIGHT_TYPE : EUC_2D
NODE_COORD_SECTION
1 0 0
2 10 0
3 13 8
4 5 14
5 -3 8
