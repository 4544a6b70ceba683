# Thesis 6.1.1, variant 3: one package within its city, the other to another city by plane.
# Also the problem of table 6.4 (iterative deepening up to bound 9).
name: logistics_table6_3_variant3
domain: logistics
init:
  - package(a,city1,1)
  - package(b,city2,2)
  - truck(truck1,city1,2)
  - pos(city1,1)
  - pos(city1,2)
  - plane(plane1,city1,2)
  - airport(city1,2)
  - airport(city2,2)
  - pos(city2,1)
  - pos(city2,2)
  - truck(truck2,city2,2)
goal:
  - package(a,city2,2)
  - package(b,city2,1)
length_bound: 9  # the shortest plan has 10 actions
