"""On-orbit crawling of the four-armed robot (paper Sec. IV-C, Table IV, Figs. 7-9 and 13).

Modules, one concept each:

- :mod:`.superellipse` -- superellipse bodies, support functions, closed-form Minkowski sums;
- :mod:`.robot` -- the four-branch robot as a Pinocchio kinematic tree, per-branch IK;
- :mod:`.environment` -- truss grid map, colliding and suspending nodes;
- :mod:`.astar` -- A* (and the Dijkstra reference) on the 8-connected node grid;
- :mod:`.locomotion` -- transition support points, the gait, the eight-direction table;
- :mod:`.units` -- kinematic co-simulation units (body, branch, gait sequencer);
- :mod:`.scenario` -- the ``crawl:`` section of a scenario file;
- :mod:`.commands` -- the ``oisi-verif crawl`` subcommand.
"""
