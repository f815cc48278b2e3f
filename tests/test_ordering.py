"""Feedthrough order (runner.ordering): a strongly connected set of components is one group, in
declaration order, between the groups that feed it and those it feeds; its components come
from the cache folder in a warm process, which imports no scipy."""
from runner.ordering import Group, order
from tests.probes import warm_without_scipy

# 3 feeds 1, 1 and 2 feed each other (a cycle of components, not of variables), 2 feeds 0
BEFORE = [(3, 1), (1, 2), (2, 1), (2, 0)]
EDGES = [("c3.y", "c1.u"), ("c1.y", "c2.u"), ("c2.y", "c1.v"), ("c2.z", "c0.u")]
OWNER = {"c0.u": 0, "c1.u": 1, "c1.v": 1, "c1.y": 1, "c2.u": 2, "c2.y": 2, "c2.z": 2,
         "c3.y": 3}


def test_a_strongly_connected_pair_is_one_group_in_feedthrough_order(tmp_path, monkeypatch):
    monkeypatch.setenv("TRIFLAP_CACHE", str(tmp_path))
    expected = [Group((3,)), Group((1, 2)), Group((0,))]
    assert order(4, BEFORE, EDGES, OWNER) == expected
    assert len(list(tmp_path.glob("ordering-strong-components-*.npy"))) == 1
    assert order(4, BEFORE, EDGES, OWNER) == expected  # read back from the cache folder
    assert order(4, [(3, 1), (1, 2), (2, 0)], EDGES[:2] + EDGES[3:], OWNER) == [
        Group((3,)), Group((1,)), Group((2,)), Group((0,))]  # no cycle: each alone


def test_a_warm_process_orders_a_cycle_without_scipy(tmp_path):
    setup = f"from runner.ordering import order\narguments = (4, {BEFORE!r}, {EDGES!r}, {OWNER!r})"
    kept = warm_without_scipy(setup, "print([group.members for group in order(*arguments)])",
                              tmp_path)
    assert kept.split() == ["[(3,),", "(1,", "2),", "(0,)]"]
