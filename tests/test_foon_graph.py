"""The state graph: shared object-state nodes, merged motion nodes, roles, goal, ingredients."""

from __future__ import annotations

from domains.foon.format import parse_subgraph, read_subgraphs
from domains.foon.graph import (
    build_graph,
    end_product,
    goal_nodes,
    ingredients,
    is_container,
    is_ingredient,
    is_tool,
    object_roles,
)

# Made-up recipes (not FOON data). Both start by putting a tomato on a board and cutting it.
SALSA = """O\ttomato\t1
S\twhole
O\tcutting board\t0
S\tempty
M\tpick-and-place\t<Assumed>
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
O\tcutting board\t0
S\tcontains\t{tomato}
//
O\ttomato\t0
S\twhole
S\ton\t[cutting board]
O\tknife\t1
M\tdice*\t<Assumed>
O\ttomato\t0
S\tdiced
S\ton\t[cutting board]
//
O\tbowl\t0
S\tcontains\t{onion}
O\ttomato\t1
S\tdiced
S\ton\t[cutting board]
M\tpour\t<Assumed>
O\tbowl\t0
S\tcontains\t{onion,tomato}
//
O\tbowl\t0
S\tcontains\t{onion,tomato}
O\tspoon\t1
M\tmix\t<Assumed>
O\tsalsa\t0
S\tcontains\t{onion,tomato}
S\tin\t[bowl]
O\tbowl\t0
S\tcontains\t{salsa}
//
"""

SALAD = """O\ttomato\t1
S\twhole
O\tcutting board\t0
S\tempty
M\tpick-and-place\t<1:00,1:02>
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
O\tcutting board\t0
S\tcontains\t{tomato}
//
O\tplate\t0
S\tempty
O\ttomato\t1
S\twhole
S\ton\t[cutting board]
M\tpick-and-place\t<Assumed>
O\tsalad\t0\t15
S\tcontains\t{tomato}
S\ton\t[plate]
O\tplate\t0
S\tcontains\t{salad}
//
"""


def salsa():
    return parse_subgraph(SALSA, name="salsa")


def salad():
    return parse_subgraph(SALAD, name="salad")


def test_roles_from_contains_states():
    roles = object_roles(salsa())
    assert roles.food == {"tomato", "onion", "salsa"}
    assert roles.containers == {"cutting board", "bowl"}
    assert roles.tools == {"knife", "spoon"}
    assert roles.produced == {"salsa"}
    assert is_ingredient("onion", salsa()) and not is_ingredient("knife", salsa())
    assert is_container("bowl", salsa()) and is_tool("spoon", salsa())


def test_ingredients_raw_in_first_appearance_order():
    assert ingredients(salsa()) == ["tomato", "onion"]
    assert ingredients(salad()) == ["tomato"]


def test_goal_without_marks_is_last_food_output():
    assert [n.label for n in goal_nodes(salsa())] == ["salsa"]
    assert end_product(salsa()) == "salsa"


def test_goal_prefers_marked_node():
    goal = goal_nodes(salad())
    assert [n.label for n in goal] == ["salad"] and goal[0].goal_mark == 15


def test_graph_edges_and_attributes():
    graph = build_graph([salsa()])
    motions = [n for n, d in graph.nodes(data=True) if d["kind"] == "motion"]
    assert len(motions) == 4
    dice = next(n for n in motions if graph.nodes[n]["label"] == "dice")
    preds = {graph.nodes[p]["label"] for p in graph.predecessors(dice)}
    succs = {graph.nodes[s]["label"] for s in graph.successors(dice)}
    assert preds == {"tomato", "knife"} and succs == {"tomato"}
    for node, data in graph.nodes(data=True):
        assert data["recipes"] == {"salsa"}
        if data["kind"] == "object":
            assert all(graph.nodes[s]["kind"] == "motion" for s in graph.successors(node))


def test_merging_two_recipes_shares_nodes():
    one, two = build_graph([salsa()]), build_graph([salad()])
    both = build_graph([salsa(), salad()])
    assert both.number_of_nodes() < one.number_of_nodes() + two.number_of_nodes()
    shared = [d for _, d in both.nodes(data=True) if d["recipes"] == {"salsa", "salad"}]
    labels = sorted(d["label"] for d in shared)
    # the whole tomato, the tomato on the board, the empty and the filled board, and the
    # identical pick-and-place unit (timestamps differ, content does not)
    assert labels == ["cutting board", "cutting board", "pick-and-place", "tomato", "tomato"]


def test_contents_order_does_not_split_a_node():
    a = parse_subgraph("O\tbowl\t0\nS\tcontains\t{a,b}\nM\tstir\nO\tbowl\t0\n", name="a")
    b = parse_subgraph("O\tbowl\t0\nS\tcontains\t{b, a}\nM\tstir\nO\tbowl\t0\n", name="b")
    assert build_graph([a, b]).number_of_nodes() == 3


def test_universal_foon_over_foon111(foon_dir):
    subgraphs = read_subgraphs(foon_dir / "subgraphs")
    graph = build_graph(subgraphs)
    units = sum(len(s.units) for s in subgraphs)
    motions = [d for _, d in graph.nodes(data=True) if d["kind"] == "motion"]
    assert 0 < len(motions) <= units
    assert any(len(d["recipes"]) > 1 for _, d in graph.nodes(data=True))
    for sub in subgraphs:
        assert ingredients(sub), sub.name
        assert end_product(sub), sub.name
