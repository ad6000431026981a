"""Small FOON texts written for the tests (never copied from FOON-111)."""

# Salt and pepper in two shakers of one label, sprinkled into a pot: two containers.
TWO_SHAKERS = """\
O\tsalt\t1
S\tin\t[shaker]
O\tshaker\t0
S\tcontains\t{salt}
O\tpot\t0
S\tempty
M\tsprinkle\t<Assumed>
O\tsalt\t1
S\tin\t[pot]
O\tpot\t0
S\tcontains\t{salt}
//
O\tpepper\t1
S\tin\t[shaker]
O\tshaker\t0
S\tcontains\t{pepper}
O\tpot\t0
S\tcontains\t{salt}
M\tsprinkle\t<Assumed>
O\tpepper\t1
S\tin\t[pot]
O\tpot\t0
S\tcontains\t{salt,pepper}
//
"""

# A lemon cut on a board, then sprinkled into a pot: the catalogue grants a lemon a cut,
# not a sprinkle (what FOON calls sprinkling a lemon is squeezing its juice).
CUT_AND_SPRINKLED_LEMON = """\
O\tlemon\t1
S\ton\t[cutting board]
O\tknife\t0
M\tslice\t<Assumed>
O\tlemon\t1
S\tsliced
S\ton\t[cutting board]
//
O\tlemon\t1
S\tsliced
S\ton\t[cutting board]
O\tpot\t0
S\tempty
M\tsprinkle\t<Assumed>
O\tlemon\t1
S\tsliced
S\tin\t[pot]
O\tpot\t0
S\tcontains\t{lemon}
//
"""
