"""Gene layout of SPEC §7: sizes, order, ranges, decoding."""

import dataclasses
import json

import numpy as np
import pytest

from pysim.engine import genome
from pysim.engine.genome import EXPERIMENTS, decode, encode, layout, layout_json


def test_sizes_of_the_three_experiments():
    assert [layout(EXPERIMENTS[e]).n for e in (1, 2, 3)] == [126, 132, 144]
    assert genome.N_NETWORK == 126  # paper: 10*8 + 8*3 weights, 11 thresholds, 11 gains


def test_neuron_by_neuron_order_and_names():
    lay = layout(EXPERIMENTS[3])
    ix = lay.index
    assert len(set(lay.names)) == lay.n
    assert (ix["h0.w0"], ix["h0.w9"], ix["h0.theta"], ix["h0.gain"]) == (0, 9, 10, 11)
    assert (ix["h7.gain"], ix["o0.w0"], ix["o0.w7"], ix["o0.theta"], ix["o2.gain"]) == (95, 96, 103, 104, 125)
    assert lay.names[126:132] == ("k0", "b0", "k1", "b1", "k2", "b2")
    assert lay.names[132:136] == ("u0f", "v0f", "u0b", "v0b")
    assert lay.names[-1] == "v2b"


def test_blocks_are_neurons_then_single_genes():
    lay = layout(EXPERIMENTS[3])
    sizes = [b - a for a, b in lay.blocks]
    assert sizes == [12] * 8 + [10] * 3 + [1] * 18
    assert lay.blocks[0] == (0, 12) and lay.blocks[10] == (116, 126)
    assert lay.network_mask.sum() == 126 and not lay.network_mask[126:].any()


@pytest.mark.parametrize(
    "name, bounds, start, unit",
    [
        ("h3.w7", (-10, 10), (-1, 1), "1"),
        ("o1.theta", (-10, 10), (-1, 1), "1"),
        ("h3.gain", (0.05, 20), (0.5, 5), "1"),
        ("k1", (1000, 20000), (4000, 6000), "N/m"),
        ("b2", (0, 200), (0, 1), "N s/m"),
        ("u0f", (0, 1), (0.4, 0.6), "1"),
        ("v1b", (-1, 1), (0.8, 1.0), "1"),
    ],
)
def test_ranges_of_spec_7(name, bounds, start, unit):
    lay = layout(EXPERIMENTS[3])
    g = lay.genes[lay.index[name]]
    assert (g.lo, g.hi, g.start_lo, g.start_hi, g.unit) == (*bounds, *start, unit)


def test_mutation_range_is_start_range_for_network_and_bounds_otherwise():
    lay = layout(EXPERIMENTS[3])
    i, k = lay.index["h0.gain"], lay.index["k0"]
    assert (lay.mutate_lo[i], lay.mutate_hi[i]) == (0.5, 5.0)
    assert (lay.mutate_lo[k], lay.mutate_hi[k]) == (1000.0, 20000.0)


def test_decode_shapes_and_placement():
    lay = layout(EXPERIMENTS[3])
    g = np.arange(2 * lay.n, dtype=float).reshape(2, lay.n)
    d = decode(lay, g)
    assert d.per_fish is True  # evolved attachments: per-fish path
    shapes = {f.name: getattr(d, f.name).shape for f in dataclasses.fields(d) if f.name != "per_fish"}
    assert shapes == {
        "W1": (2, 10, 8),
        "th1": (2, 8),
        "a1": (2, 8),
        "W2": (2, 8, 3),
        "th2": (2, 3),
        "a2": (2, 3),
        "k": (2, 3),
        "b": (2, 3),
        "u": (2, 3, 2),
        "v": (2, 3, 2),
        "front": (2, 3),
        "back": (2, 3),
        "on": (2, 3),
    }
    assert d.front[1].tolist() == [0, 1, 2] and d.back[1].tolist() == [3, 4, 5] and d.on.all()  # the paper's plan
    assert decode(layout(EXPERIMENTS[2]), g[:, :132]).per_fish is False
    n = lay.n
    assert d.W1[1, 4, 3] == n + 3 * 12 + 4  # hidden neuron 3, input 4
    assert d.th1[0, 5] == 5 * 12 + 10 and d.a1[0, 5] == 5 * 12 + 11
    assert d.W2[0, 6, 2] == 96 + 2 * 10 + 6  # output neuron 2, hidden input 6
    assert d.th2[0, 1] == 96 + 10 + 8 and d.a2[0, 2] == 96 + 20 + 9
    assert d.k[0].tolist() == [126, 128, 130] and d.b[0].tolist() == [127, 129, 131]
    assert d.u[0, 1].tolist() == [136, 138] and d.v[0, 2].tolist() == [141, 143]
    np.testing.assert_array_equal(encode(lay, d), g)


def test_genes_not_evolved_take_model_defaults():
    lay = layout(EXPERIMENTS[1])
    d = decode(lay, np.zeros((4, 126)))
    assert np.all(d.k == 5000.0) and np.all(d.b == 0.1)
    assert np.all(d.u == 0.5) and np.all(d.v == 1.0)
    assert np.all(decode(lay, np.zeros((1, 126)), {"k": 7000.0}).k == 7000.0)
    d2 = decode(layout(("network", "attachments")), np.zeros((1, 138)))
    assert np.all(d2.k == 5000.0) and np.all(d2.u == 0.0)


def test_decode_wrong_length_names_the_expected_shape():
    with pytest.raises(ValueError, match=r"shape \(P, 132\)"):
        decode(layout(EXPERIMENTS[2]), np.zeros((3, 126)))


def test_groups_are_canonical_and_network_always_on():
    assert layout("springs").groups == ("network", "springs")
    assert layout(["attachments", "network"]).n == 138
    with pytest.raises(ValueError, match="allowed: \\['network', 'springs', 'attachments', 'bodyplan'\\]"):
        layout(("network", "fins"))


def test_layout_json_is_plain_data_for_the_web_page():
    d = json.loads(json.dumps(layout_json(EXPERIMENTS[2])))
    assert d["n"] == 132 and d["genes"][126]["name"] == "k0"
    assert d["genes"][126]["unit"] == "N/m" and d["defaults"]["k"] == 5000.0
    assert d["experiments"]["3"] == ["network", "springs", "attachments"]
    assert len(d["blocks"]) == 11 + 6


def test_the_body_plan_layout_of_experiment_4():
    lay = layout(EXPERIMENTS[4])
    # 16-8-6 network: 8 * (16 + 2) + 6 * (8 + 2); 6 pair slots of k, b, 4 attachments, 3 plan genes
    assert lay.n_pairs == 6 and lay.n == 144 + 60 + 6 * (2 + 4 + 3) == 258
    assert lay.names[204:206] == ("k0", "b0") and lay.names[216:220] == ("u0f", "v0f", "u0b", "v0b")
    assert lay.names[240:243] == ("on0", "front0", "span0") and lay.names[-1] == "span5"
    g = lay.genes[lay.index["front3"]]
    assert (g.lo, g.hi, g.unit, g.group) == (0.0, 5.0, "body", "bodyplan")
    assert lay.genes[lay.index["span0"]].lo == 1.0 and lay.genes[lay.index["span0"]].hi == 6.0


@pytest.mark.parametrize(
    "on, front, span, expect",
    [
        (0.5, 0.0, 1.0, (True, 0, 1)),  # on from 0.5; the head to body 2
        (0.49, 2.9, 3.99, (False, 2, 5)),  # off; floor(2.9) = 2, 2 + 3 = 5
        (1.0, 5.0, 6.0, (True, 4, 5)),  # the bounds' ends: front clipped to 4, cut at the tail
        (0.7, 3.2, 4.5, (True, 3, 5)),  # a span past the tail ends at the tail
    ],
)
def test_body_plan_genes_map_to_bodies(on, front, span, expect):
    lay = layout(EXPERIMENTS[4])
    g = np.zeros((1, lay.n))
    g[0, [lay.index["on1"], lay.index["front1"], lay.index["span1"]]] = on, front, span
    d = decode(lay, g)
    assert (bool(d.on[0, 1]), int(d.front[0, 1]), int(d.back[0, 1])) == expect
    assert d.W1.shape == (1, 16, 8) and d.W2.shape == (1, 8, 6) and d.k.shape == (1, 6) and d.per_fish
    back = decode(lay, encode(lay, d))  # encode writes the middle of each interval
    assert (back.on == d.on).all() and (back.front == d.front).all() and (back.back == d.back).all()
