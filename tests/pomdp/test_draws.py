"""The categorical draw is Generator.choice's, number for number."""

import numpy as np

from cobot_drake.pomdp.draws import categorical, cumulative, from_cumulative


def test_a_draw_is_the_index_and_the_stream_of_generator_choice():
    shapes = np.random.default_rng(0)
    for trial in range(300):
        n = int(shapes.integers(1, 12))
        p = shapes.random(n) * (shapes.random(n) < 0.7)  # zeros too
        if p.sum() == 0:
            p[0] = 1.0
        p = p / p.sum()
        ours, theirs = np.random.default_rng(trial), np.random.default_rng(trial)
        table = cumulative(np.stack([p, p[::-1]]))
        for _ in range(20):
            assert categorical(ours, p) == int(theirs.choice(n, p=p))
            assert from_cumulative(ours, table[1]) == int(theirs.choice(n, p=p[::-1]))
        assert ours.random() == theirs.random()  # the same numbers consumed
