"""Robots with two cables, in closed form (section IV of the paper): the coupler curves of
the two operation modes and the inverse problem on them."""
