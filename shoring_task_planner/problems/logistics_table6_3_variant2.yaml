# Thesis 6.1.1, variant 2: two packages, each shipped within its own city.
name: logistics_table6_3_variant2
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
  - package(a,city1,2)
  - package(b,city2,1)
length_bound: 7  # the shortest plan has 7 actions
