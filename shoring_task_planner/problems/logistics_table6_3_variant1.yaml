# Thesis 6.1.1, listing 6.1: ship package a from (city1, 1) to (city2, 1).
# The state order is the listing's; it decides the order in which bindings are tried.
name: logistics_table6_3_variant1
domain: logistics
init:
  - package(a,city1,1)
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
  - package(a,city2,1)
length_bound: 9  # the shortest plan has 10 actions
