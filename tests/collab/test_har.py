import numpy as np
import pytest

from cobot_drake.collab.har import (GESTURES, JOINTS, GestureClassifier, HARConfig, overall_error, pose,
                                    sample_window)


@pytest.fixture(scope="module")
def recognizer():
    return GestureClassifier()


@pytest.fixture(scope="module")
def confusion(recognizer):
    return recognizer.confusion(per_class=300, seed=7)


def test_skeleton_has_at_least_15_joints_and_gestures_differ():
    assert len(JOINTS) >= 15
    poses = {g: pose(g, 1.5) for g in GESTURES}
    assert all(p.shape == (len(JOINTS), 3) for p in poses.values())
    hand = JOINTS.index("r_hand")
    assert poses["graspAttempt"][hand, 0] > poses["idle"][hand, 0] + 0.3  # reaches to the belt
    assert poses["warnRobot"][hand, 2] > poses["graspAttempt"][hand, 2]  # stop gesture is higher
    assert pose("walkAway", 3.0)[JOINTS.index("torso"), 0] < -2.0  # gone from the belt
    with pytest.raises(ValueError):
        pose("dance", 0.0)


def test_default_error_is_about_ten_percent_with_grasp_warn_the_main_confusion(confusion):
    error = overall_error(confusion)
    print("HAR confusion (rows true, columns predicted):", GESTURES, "\n", np.round(confusion, 3), "\nerror", error)
    assert 0.08 <= error <= 0.12
    g, w = GESTURES.index("graspAttempt"), GESTURES.index("warnRobot")
    off = confusion.copy()
    np.fill_diagonal(off, 0)
    pair = off + off.T
    assert np.unravel_index(np.argmax(pair), pair.shape) in ((g, w), (w, g))


def test_noise_level_is_a_parameter():
    quiet = overall_error(GestureClassifier(HARConfig(sensor_noise_m=0.01)).confusion(150, seed=3))
    loud = overall_error(GestureClassifier(HARConfig(sensor_noise_m=0.08)).confusion(150, seed=3))
    assert quiet < 0.06 < 0.12 < loud


def test_training_is_reproducible_and_confidence_is_a_probability(recognizer):
    again = GestureClassifier(HARConfig(train_per_class=400))
    x = sample_window("warnRobot", np.random.default_rng(5), recognizer.config)
    a, b = recognizer.classify(x), again.classify(x)
    assert a == b and 0.0 < a.confidence <= 1.0


def test_oracle_passes_true_gestures():
    oracle = GestureClassifier(oracle=True)
    assert oracle.classify(np.zeros((10, 15, 3)), "lookAround").gesture == "lookAround"
    assert np.allclose(oracle.confusion(20), np.eye(len(GESTURES)))


def test_the_loop_sees_the_calibrated_error():
    """In the loop (frames sampled on the recognizer's own clock from each step's onset), the
    error per gesture, averaged over the gestures, is the calibrated 10 % (measured: 8.6 % over
    784 steps of 4 scenarios)."""
    from collections import defaultdict
    from cobot_drake.cell import scenario_runner
    from cobot_drake.scenario import ScenarioConfig
    wrong = defaultdict(list)
    for seed in range(4):
        for t in scenario_runner(ScenarioConfig(robot="reactive", tasks=40, seed=seed)).run():
            for d in t.decisions:
                wrong[d.human_action].append(d.observation.split("|")[0] != d.human_action)
    assert set(wrong) == set(GESTURES)
    assert 0.06 <= np.mean([np.mean(v) for v in wrong.values()]) <= 0.14


def test_every_noise_level_scales_the_same_draws():
    """The windows a confusion matrix or the training sees are sample_window's from one generator,
    and their noise is σ times draws that do not depend on σ (common random numbers for the
    noise bisection). They are drawn as a stack, a gesture's windows at once: each is still the
    one window's, bit for bit."""
    from cobot_drake.collab.har import GESTURES, _noisy_windows
    for config, per_class in ((HARConfig(sensor_noise_m=0.03), 30), (HARConfig(rate_hz=7.0, window_s=1.3), 4)):
        rng = np.random.default_rng(9)
        expected = [(k, sample_window(g, rng, config)) for k, g in enumerate(GESTURES) for _ in range(per_class)]
        got = list(zip(*_noisy_windows(config, per_class, 9)))
        assert [k for k, _ in got] == [k for k, _ in expected]
        assert all(np.array_equal(a, b) for (_, a), (_, b) in zip(got, expected))
    config = HARConfig(sensor_noise_m=0.03)
    got = list(zip(*_noisy_windows(config, 2, 9)))
    louder = list(zip(*_noisy_windows(HARConfig(sensor_noise_m=0.06), 2, 9)))
    quiet = list(zip(*_noisy_windows(HARConfig(sensor_noise_m=0.0), 2, 9)))
    for (_, a), (_, b), (_, c) in zip(got, louder, quiet):
        np.testing.assert_allclose(b - c, 2 * (a - c), atol=1e-12)


def test_the_stacked_windows_are_classified_as_each_window_alone():
    """The confusion matrix and the training read a stack of windows at once: each row of the
    stack's features, and each prediction, is the one window's, bit for bit."""
    from cobot_drake.collab.har import GESTURES, _noisy_windows, features
    for sigma in (0.0, 0.022, 0.2):
        recognizer = GestureClassifier(HARConfig(sensor_noise_m=sigma))
        truth, windows = _noisy_windows(recognizer.config, 40, 5)
        stacked = features(windows)
        assert all(np.array_equal(stacked[n], features(w)) for n, w in enumerate(windows))
        expected = np.zeros((len(GESTURES), len(GESTURES)))
        for k, w in zip(truth, windows):
            expected[k, GESTURES.index(recognizer.classify(w).gesture)] += 1
        assert np.array_equal(recognizer.confusion(40, 5), expected / 40)
    with pytest.raises(ValueError, match=r"\(frames, 15, 3\) or a stack of them .* got \(10, 15\)"):
        features(np.zeros((10, 15)))


def test_the_poses_of_a_window_are_each_times_pose_alone():
    """A window's frames are computed at once: each frame is the pose of its time alone, bit for bit."""
    from cobot_drake.collab.har import Person, Repetition, poses
    rng = np.random.default_rng(4)
    for k in range(60):
        gesture = GESTURES[k % len(GESTURES)]
        person, rep = Person.sample(rng), Repetition.sample(rng)
        times = [0.0, 1.2 / person.pace, *rng.uniform(0.0, 4.0, 6)]
        window = poses(gesture, times, person, rep)
        assert all(np.array_equal(window[i], pose(gesture, t, person, rep)) for i, t in enumerate(times))
