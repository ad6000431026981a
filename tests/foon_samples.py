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

# Potatoes poured whole from a bag into a pot (FOON pours what a cook tips out of a bag;
# the catalogue pours no potato), then boiled: a recipe that asks more than the catalogue.
POURED_POTATOES = """\
O\tpotato\t1
S\twhole
S\tin\t[bag]
O\tbag\t0
S\tcontains\t{potato}
O\tpot\t0
S\tempty
M\tpour\t<Assumed>
O\tpotato\t1
S\twhole
S\tin\t[pot]
O\tbag\t0
S\tempty
O\tpot\t0
S\tcontains\t{potato}
//
O\tpot\t1
S\tcontains\t{potato}
O\tstove\t0
S\toff
M\tpick-and-place\t<Assumed>
O\tpot\t1
S\ton\t[stove]
S\tcontains\t{potato}
//
O\tstove\t1
S\toff
M\tturn on\t<Assumed>
O\tstove\t1
S\ton
//
O\tpotato\t1
S\twhole
S\tin\t[pot]
O\tpot\t0
S\ton\t[stove]
S\tcontains\t{potato}
O\tstove\t0
S\ton
M\tboil\t<Assumed>
O\tpotato\t1
S\tboiled
S\tin\t[pot]
//
"""

# Bread on a plate, and a napkin laid beside it: the file lays the napkin out, though its
# reading counts no napkin among the ingredients.
BREAD_AND_NAPKIN = """\
O\tbread\t1
S\tsliced
S\tin\t[bag]
O\tplate\t0
S\tempty
M\tpick-and-place\t<Assumed>
O\tbread\t1
S\tsliced
S\ton\t[plate]
//
O\tnapkin\t1
S\ton\t[table]
O\tplate\t0
S\tcontains\t{bread}
M\tpick-and-place\t<Assumed>
O\tnapkin\t1
S\ton\t[plate]
//
"""
