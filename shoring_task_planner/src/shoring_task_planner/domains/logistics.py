"""The logistics domain of thesis 6.1.1, as reconstructed to reproduce tables 6.3 and 6.4.

Trucks drive between positions of one city, planes fly between airports,
packages are loaded and unloaded (a package in a vehicle is
``package(P, Vehicle, 0)``). Vehicle capacity is not enforced, as in the
thesis. Operator order: the order in which 6.1.1 lists the actions.
"""

from ..strips import Domain, Operator

_op = Operator.from_text

PREDICATES = {
    "package": 3,  # package(Name, City or vehicle, Id or 0)
    "truck": 3,  # truck(Name, City, Id)
    "pos": 2,  # pos(City, Id)
    "plane": 3,  # plane(Name, City, Id)
    "airport": 2,  # airport(City, Id)
}

# PDDL types of the arguments (pddl_export); integers are "num".
ARG_TYPES = {
    "package": ("parcel", "holder", "num"),
    "truck": ("lorry", "city", "num"),
    "pos": ("city", "num"),
    "plane": ("aircraft", "city", "num"),
    "airport": ("city", "num"),
}
TYPE_PARENTS = {
    "parcel": "object",
    "holder": "object",  # where a package is: a city or a vehicle
    "city": "holder",
    "vehicle": "holder",
    "lorry": "vehicle",
    "aircraft": "vehicle",
    "num": "object",
}


def operators():
    return (
        _op(
            "loadTruck(P,T)",
            ["package(P,C,I)", "truck(T,C,I)"],
            [],
            ["package(P,C,I)"],
            ["package(P,T,0)"],
        ),
        _op(
            "unloadTruck(T)",
            ["package(P,T,0)", "truck(T,C,I)"],
            [],
            ["package(P,T,0)"],
            ["package(P,C,I)"],
        ),
        _op(
            "driveTruck(T,C,I)",
            ["truck(T,C,I0)", "pos(C,I)"],
            ["truck(T,C,I)"],
            ["truck(T,C,I0)"],
            ["truck(T,C,I)"],
        ),
        _op(
            "loadPlane(P,PL)",
            ["package(P,C,I)", "plane(PL,C,I)"],
            [],
            ["package(P,C,I)"],
            ["package(P,PL,0)"],
        ),
        _op(
            "unloadPlane(PL)",
            ["package(P,PL,0)", "plane(PL,C,I)"],
            [],
            ["package(P,PL,0)"],
            ["package(P,C,I)"],
        ),
        _op(
            "flyPlane(PL,C,I)",
            ["plane(PL,C0,I0)", "airport(C,I)"],
            ["plane(PL,C,I)"],
            ["plane(PL,C0,I0)"],
            ["plane(PL,C,I)"],
        ),
    )


def domain():
    return Domain(
        name="logistics",
        operators=operators(),
        predicates=PREDICATES,
        arg_types=ARG_TYPES,
        type_parents=TYPE_PARENTS,
    )
