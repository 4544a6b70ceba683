cmake_minimum_required(VERSION 3.0.2)
project(shoring_arm)

# Placeholder package: it has no code yet (see README.md).
find_package(catkin REQUIRED)

catkin_package()
