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
