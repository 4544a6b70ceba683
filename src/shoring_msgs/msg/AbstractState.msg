# An abstract (symbolic) state of the world: the set of atoms that hold.
# Atoms that are not listed are false (closed-world assumption). The order carries no meaning.
Atom[] atoms     # true atoms, without duplicates
