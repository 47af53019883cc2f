"""The Task 3 baseline: its hand geometry, its vision, and one pg2 trial per head end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest


def _without_floor_steps():
    """The baseline with its floor pull, sweep and twist off (on by default since 2026-12-24),
    for the tests of the steps before them and of one floor step alone."""
    from clothlab.protocols.baselines.dressing import StrategyDressing

    s = StrategyDressing()
    s.floor_pull_m = s.floor_sweep_m = s.floor_twist_rad = 0.0
    s.sweep_after_pull, s.pull_stretch_max = False, s.stretch
    return s


def test_the_hand_geometry_the_baseline_plans_with_is_the_models():
    from clothlab.protocols.baselines.dressing import (
        HAND_CAPSULE_OFFSET_M,
        HAND_CAPSULE_RADIUS_M,
    )
    from clothlab.robots.mjcf import build_team_model

    team = build_team_model("panda-pair-dressing")
    m, mem = team.model, team.members["left"]
    capsules = [g for g in mem.gripper_geoms if m.geom_type[g] == 3]  # the hand's capsule
    assert len(capsules) == 1
    g = capsules[0]
    assert m.geom_size[g][0] == pytest.approx(HAND_CAPSULE_RADIUS_M)
    import mujoco

    d = team.data
    d.qpos[:] = team.home_qpos()
    mujoco.mj_kinematics(m, d)
    tcp = d.site(mem.ee_site).xpos
    axis = d.site(mem.ee_site).xmat.reshape(3, 3)[:, 2]
    along = (d.geom_xpos[g] - tcp) @ -axis  # from the tool centre point back up the tool axis
    assert along == pytest.approx(HAND_CAPSULE_OFFSET_M, abs=2e-3)


def test_the_free_halves_of_the_head_are_read_from_the_picture():
    from clothlab.platform.head_scene import HEAD_BGR
    from clothlab.protocols.baselines.vision import head_free_halves
    from clothlab.protocols.strategy import Observation

    mpp, img = 0.002, np.full((200, 200, 3), 235, np.uint8)
    origin = (-0.2, 0.2)  # pixel (0, 0) at x = -0.2, y = 0.2: the head at the centre
    rows, cols = np.mgrid[0:200, 0:200]
    x, y = origin[0] + (cols + 0.5) * mpp, origin[1] - (rows + 0.5) * mpp
    disc = x**2 + y**2 < 0.05**2
    img[disc] = HEAD_BGR
    img[disc & (x < 0)] = (200, 130, 50)  # cloth covers the left half
    obs = Observation(0.0, img, mpp, origin, {}, {}, {})
    left, right = head_free_halves(obs, (0.0, 0.0), 0.05, 0.0)
    assert left == pytest.approx(0.0) and right == pytest.approx(1.0)
    front, back = head_free_halves(obs, (0.0, 0.0), 0.05, np.pi / 2)
    assert front == pytest.approx(0.5, abs=0.03) and back == pytest.approx(0.5, abs=0.03)


def test_the_rim_outside_the_head_tells_cloth_round_it_from_a_panel_edge():
    from clothlab.platform.head_scene import HEAD_BGR
    from clothlab.protocols.baselines.vision import head_rim_cloth_halves
    from clothlab.protocols.strategy import Observation

    mpp, img = 0.002, np.full((200, 200, 3), 235, np.uint8)  # the table
    origin = (-0.2, 0.2)
    rows, cols = np.mgrid[0:200, 0:200]
    x, y = origin[0] + (cols + 0.5) * mpp, origin[1] - (rows + 0.5) * mpp
    r = np.hypot(x, y)
    img[r < 0.10] = (200, 130, 50)  # a shirt all round the head ...
    img[r < 0.05] = HEAD_BGR  # ... seen through its opening
    obs = Observation(0.0, img, mpp, origin, {}, {}, {})
    assert head_rim_cloth_halves(obs, (0.0, 0.0), 0.05, 0.0) == pytest.approx((1.0, 1.0))
    img[x > 0] = 235  # a panel ending at the head's middle: the right half's rim sees table
    img[(r < 0.05) & (x > 0)] = HEAD_BGR
    left, right = head_rim_cloth_halves(obs, (0.0, 0.0), 0.05, 0.0)
    assert left == pytest.approx(1.0) and right == pytest.approx(0.0)


def test_centring_moves_the_opening_towards_the_covered_half():
    """Seen through the opening, the head's +y half is free: the opening lies towards +y, so it
    must move to -y, towards the half the cloth still covers (the picture convention above)."""
    from clothlab.protocols.baselines.dressing import centring_move

    assert centring_move(0.0, 0.6, 0.03) == pytest.approx(-0.018)  # +y half free: go to -y
    assert centring_move(0.5, 0.1, 0.03) == pytest.approx(0.012)  # -y half free: go to +y
    assert centring_move(0.3, 0.3, 0.03) == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("head", ["sh", "bh"])
def test_one_pg2_trial_per_head_runs_end_to_end(head, tmp_path, capsys):
    from clothlab.cli.main import main

    args = ["protocol", "run", "dressing", "--head", head, "--start", "pg2", "--tshirt", "hm-s",
            "--trials", "1", "--quiet", "--out", str(tmp_path)]  # fmt: skip
    assert main(args) == 0
    sheet = json.loads((tmp_path / "score_sheet.json").read_text())
    assert sheet["object_code"] == f"[{head}]" and sheet["variant"] == head
    seg = sheet["trials"][0]["segments"][0]
    assert seg["phases"]["MAN"] in (0, 1) and seg["phases"]["GR1"] is None
    assert any("neck ring" in n for n in seg["notes"])  # the judge's dressing state
    assert set(seg["forces"]) == {"left", "right"}  # the joint-torque estimates during MAN
    head_max = seg["measurements"]["head_force_max_N"]
    assert head_max is not None and head_max > 0.0  # the shirt touched the head
    assert (tmp_path / "score_sheet.xlsx").exists()
    assert sheet["published"]["time_s"] is not None  # Table C.2's row for the comparison


def test_a_restart_backs_straight_up_before_moving_sideways():
    from types import SimpleNamespace

    from clothlab.protocols.baselines.dressing import StrategyDressing

    moves = []
    trial = SimpleNamespace(episode=SimpleNamespace(move=moves.append))
    s = StrategyDressing()
    s._commanded = None
    s._retreat(trial, hover=1.0)
    assert moves == []  # nothing commanded yet: nothing to back out of
    s._go(trial, (0.02, -0.01, 0.90), 0.08, 0.1)  # where an attempt gave up: low, off-centre
    moves.clear()
    s._retreat(trial, hover=1.0)
    tcps = np.array([[f[m].position_m for m in ("left", "right")] for f in moves])  # (k, 2, 3)
    assert len(moves) == 5  # 0.10 m in 0.02 m steps
    np.testing.assert_allclose(
        tcps[:, :, :2], np.broadcast_to(tcps[0, :, :2], tcps[:, :, :2].shape)
    )
    z = tcps[:, 0, 2]
    assert np.all(np.diff(z) > 0) and z[-1] == pytest.approx(z[0] + 0.08)
    assert s._commanded[0][2] == pytest.approx(1.0)


def test_a_restart_the_arms_cannot_finish_rising_goes_on_from_well_above_the_head_only():
    from types import SimpleNamespace

    from clothlab.errors import UnreachableError
    from clothlab.protocols.baselines.dressing import StrategyDressing

    def move(poses):  # the arms reach up to z = 0.95 only
        if poses["left"].position_m[2] > 0.95 + 1e-9:
            raise UnreachableError("keyframe unreachable for right")
        moves.append(poses)

    moves, events = [], []
    trial = SimpleNamespace(
        episode=SimpleNamespace(move=move, event=lambda kind, **d: events.append((kind, d)))
    )
    s = StrategyDressing()
    s._sideways_clear_z = 0.92
    s._go(trial, (0.0, -0.04, 0.89), 0.08, 0.0)
    moves.clear()
    s._retreat(trial, hover=1.0)  # up to 0.95, then on from there
    assert [m["left"].position_m[2] for m in moves] == pytest.approx([0.91, 0.93, 0.95])
    assert events and events[0][0] == "retreat_stopped"
    assert events[0][1]["z_m"] == pytest.approx(0.95)
    assert s._commanded[0][2] == pytest.approx(0.95)
    s._sideways_clear_z = 0.97  # stuck lower than that: the error stands
    with pytest.raises(UnreachableError):
        s._retreat(trial, hover=1.0)
    s._sideways_clear_z = None  # and without a head known
    with pytest.raises(UnreachableError):
        s._retreat(trial, hover=1.0)


def test_the_descent_keeps_the_centred_position_not_the_heads():
    from types import SimpleNamespace

    s = _without_floor_steps()
    s.wiggle_m = 0.0
    centres = []
    s._go = lambda trial, centre, opening, yaw: centres.append(np.array(centre, dtype=float))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    s._descent_floor = lambda head, table_z, centre_xy, opening: 0.90
    s._descent_opening = lambda head, table_z, centre_xy, neck_width_m: 0.15
    centred = np.array([0.01, -0.0587, 1.0])  # where the centring found the opening
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: SimpleNamespace(neck_width_m=0.154)),
        episode=SimpleNamespace(event=lambda kind, **detail: None),
    )
    done = s._descend(trial, None, 0.73, centred, np.random.default_rng(0))
    assert done and len(centres) == 5  # 1.00 → 0.90 m in 2 cm steps
    np.testing.assert_allclose(np.array(centres)[:, :2], np.tile(centred[:2], (5, 1)))
    assert centres[-1][2] == pytest.approx(0.90)


def _hands_clear(s, head, centre, opening) -> bool:
    from clothlab.platform.head_scene import head_distance
    from clothlab.protocols.baselines.dressing import (
        FINGER_HALF_WIDTH_M,
        HAND_CAPSULE_OFFSET_M,
        HAND_CAPSULE_RADIUS_M,
    )

    lean = HAND_CAPSULE_OFFSET_M * np.array([np.sin(s.tilt_rad), 0.0, np.cos(s.tilt_rad)])
    for side in (-1.0, 1.0):
        tcp = np.asarray(centre, float) + np.array([0.5 * side * opening, 0.0, 0.0])
        capsule = tcp + lean * [side, 1.0, 1.0]
        d_hand = head_distance(head, 0.73, capsule[None])[0][0] - HAND_CAPSULE_RADIUS_M
        d_tip = head_distance(head, 0.73, tcp[None])[0][0] - FINGER_HALF_WIDTH_M
        if min(d_hand, d_tip) < s.clearance_m - 1e-9:
            return False
    return True


@pytest.mark.parametrize("sweep", [0.03, 0.08])
def test_the_floor_sweep_steps_to_each_side_and_back_at_the_floor_clear_of_the_head(sweep):
    """To -y, to +y, back: in steps of at most 2 cm (one joint-space move across the head brought
    the left robot into it at 8 cm), pausing at each end and back on the axis."""
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m))
    s = _without_floor_steps()
    s.wiggle_m, s.floor_sweep_m = 0.0, sweep
    log = []
    s._go = lambda trial, centre, opening, yaw: log.append(("go", np.array(centre, float), opening))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        episode=SimpleNamespace(
            event=lambda kind, **d: log.append(("event", kind)),
            wait=lambda t: log.append(("wait", t)),
        ),
    )
    start = np.array([*head.xy_m, 1.0])
    assert s._descend(trial, head, 0.73, start, np.random.default_rng(0))
    k = log.index(("event", "floor_sweep"))
    floor = log[k - 1][1][2]
    after = log[k + 1 :]
    y = np.array([e[1][1] - start[1] for e in after if e[0] == "go"])
    paused = [after[i - 1][1][1] - start[1] for i, e in enumerate(after) if e[0] == "wait"]
    np.testing.assert_allclose(paused, [-sweep, sweep, 0.0], atol=1e-12)
    assert np.all(np.abs(np.diff(np.r_[0.0, y])) <= s.sweep_step_m + 1e-12)
    assert y.min() == pytest.approx(-sweep) and y.max() == pytest.approx(sweep)
    assert len(y) == 2 * int(np.ceil(sweep / s.sweep_step_m - 1e-9)) + int(
        np.ceil(2 * sweep / s.sweep_step_m - 1e-9)
    )
    for e in after:
        if e[0] == "go":
            assert e[1][0] == pytest.approx(start[0]) and e[1][2] == pytest.approx(floor)
            assert _hands_clear(s, head, e[1], e[2])  # off the axis, the hands are farther away


@pytest.mark.parametrize(("size", "widest"), [("sh", 1.05), ("bh", 1.05), ("bh", 1.40)])
def test_the_floor_pull_opens_the_formation_then_goes_below_the_cut_clear_of_the_head(size, widest):
    """Small head: from the floor the team opens to 1.05 A at the same height, then goes down in
    2 cm steps to the pull depth below the cut, every pose clear of the head. Big head: the
    hands opened to 1.05 A do not clear it below the floor, so the team stays and says so;
    allowed up to 1.40 A (``pull_stretch_max``) they open wider and go down as round the small
    one."""
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size=size, neck_length_m=shirt.neck_length_m))
    s = _without_floor_steps()
    s.wiggle_m, s.floor_pull_m, s.pull_stretch_max = 0.0, 0.05, widest
    goes, events = [], []
    s._go = lambda trial, centre, opening, yaw: goes.append((np.array(centre, float), opening))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        episode=SimpleNamespace(
            event=lambda kind, **d: events.append((kind, d)), wait=lambda t: None
        ),
    )
    start = np.array([*head.xy_m, 1.0])
    assert s._descend(trial, head, 0.73, start, np.random.default_rng(0))
    pull = [d for kind, d in events if kind == "floor_pull"]
    assert len(pull) == 1
    descent = next(d for kind, d in events if kind == "descent")
    cut = head.planes(0.73)["cut"]
    wide = s.stretch * shirt.neck_width_m
    if size == "bh" and widest == s.stretch:
        assert pull[0]["skipped"] and goes[-1][0][2] == pytest.approx(descent["floor_m"])
        return
    if size == "bh":
        wide = pull[0]["opening_m"]
        assert 1.2 * shirt.neck_width_m < wide < widest * shirt.neck_width_m
    assert not pull[0]["skipped"] and pull[0]["z_m"] == pytest.approx(cut - 0.05)
    i = next(k for k, (_, opening) in enumerate(goes) if opening == pytest.approx(wide))
    opened, down = goes[i], goes[i + 1 :]
    assert opened[0][2] == pytest.approx(descent["floor_m"])  # opens where the descent ended
    z = np.array([c[2] for c, _ in down])
    assert np.all(np.diff(np.r_[opened[0][2], z]) >= -0.02 - 1e-12) and np.all(np.diff(z) < 0)
    assert z[-1] == pytest.approx(cut - 0.05)
    for centre, opening in [opened, *down]:
        assert opening == pytest.approx(wide) and _hands_clear(s, head, centre, opening)
    assert not _hands_clear(s, head, down[-1][0], descent["opening_m"])  # why it must open


def test_the_sweep_after_the_pull_runs_at_the_pull_depth_with_the_opened_formation():
    """``sweep_after_pull``: floor, pull, then the sweep at the pull's depth and opening."""
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m))
    s = _without_floor_steps()
    s.wiggle_m, s.floor_pull_m, s.floor_sweep_m, s.sweep_after_pull = 0.0, 0.05, 0.04, True
    log = []
    s._go = lambda trial, centre, opening, yaw: log.append(("go", np.array(centre, float), opening))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        episode=SimpleNamespace(event=lambda kind, **d: log.append(("event", kind, d)),
                                wait=lambda t: None),
    )  # fmt: skip
    start = np.array([*head.xy_m, 1.0])
    assert s._descend(trial, head, 0.73, start, np.random.default_rng(0))
    kinds = [e[1] for e in log if e[0] == "event"]
    assert kinds == ["descent", "floor_pull", "floor_sweep"]
    k = next(i for i, e in enumerate(log) if e[:2] == ("event", "floor_sweep"))
    depth = head.planes(0.73)["cut"] - 0.05
    assert log[k][2]["z_m"] == pytest.approx(depth)
    after = [e for e in log[k + 1 :] if e[0] == "go"]
    wide = s.stretch * shirt.neck_width_m
    y = np.array([e[1][1] - start[1] for e in after])
    assert y.min() == pytest.approx(-0.04) and y.max() == pytest.approx(0.04) and y[-1] == 0.0
    for e in after:
        assert e[1][2] == pytest.approx(depth) and e[2] == pytest.approx(wide)
        assert _hands_clear(s, head, e[1], e[2])


@pytest.mark.parametrize("pull", [0.0, 0.05])
def test_the_twist_turns_the_formation_both_ways_and_back_at_the_lowest_point(pull):
    """``floor_twist_rad``: last, at the pull's depth (or the floor), the formation turns to +θ,
    −θ and back about its centre, in steps of at most ``twist_step_rad``, pausing at each end."""
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m))
    s = _without_floor_steps()
    s.wiggle_m, s.floor_pull_m, s.floor_twist_rad = 0.0, pull, 0.12
    log = []
    s._go = lambda trial, centre, opening, yaw: log.append(("go", np.array(centre), opening, yaw))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        episode=SimpleNamespace(event=lambda kind, **d: log.append(("event", kind, d)),
                                wait=lambda t: log.append(("wait",))),
    )  # fmt: skip
    start = np.array([*head.xy_m, 1.0])
    assert s._descend(trial, head, 0.73, start, np.random.default_rng(0))
    k = next(i for i, e in enumerate(log) if e[:2] == ("event", "floor_twist"))
    assert k == max(i for i, e in enumerate(log) if e[0] == "event")  # the last step
    before = [e for e in log[:k] if e[0] == "go"][-1]
    turns = [e for e in log[k + 1 :] if e[0] == "go"]
    yaw = np.array([e[3] for e in turns])
    assert yaw.max() == pytest.approx(0.12) and yaw.min() == pytest.approx(-0.12)
    assert yaw[-1] == 0.0 and np.all(np.abs(np.diff(np.r_[0.0, yaw])) <= s.twist_step_rad + 1e-12)
    paused = [log[i - 1][3] for i in range(k + 1, len(log)) if log[i][0] == "wait"]
    np.testing.assert_allclose(paused, [0.12, -0.12, 0.0], atol=1e-12)
    for e in turns:  # where the team stood, as open as it was
        np.testing.assert_allclose(e[1], before[1])
        assert e[2] == pytest.approx(before[2])
    if pull:
        assert before[1][2] == pytest.approx(head.planes(0.73)["cut"] - pull)


@pytest.mark.parametrize("size", ["sh", "bh"])
def test_the_descent_holds_the_collar_as_narrow_as_the_hands_clearing_the_head_allow(size):
    """Small head: the narrowest opening whose hands pass below the cut, where the collar held
    between them clears the head by more (measured on the planar ellipse of its length); big
    head: no opening gets the hands there, the descent keeps 1.05 A."""
    import math

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.baselines.dressing import StrategyDressing

    s, shirt = StrategyDressing(), get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size=size, neck_length_m=shirt.neck_length_m))
    a, cut = shirt.neck_width_m, head.planes(0.0)["cut"]
    opening = s._descent_opening(head, 0.0, head.xy_m, a)
    if size == "bh":
        assert opening == pytest.approx(s.stretch * a)
        return
    assert s.stretch_min * a <= opening < s.stretch * a
    assert s._lowest(head, 0.0, head.xy_m, opening) < cut  # the hands get past the head
    assert s._lowest(head, 0.0, head.xy_m, opening - 0.01 * a) >= cut  # and no narrower one

    def across(chord: float) -> float:  # the collar as an ellipse of its length, Ramanujan
        lo, hi, half = 0.0, chord, 0.5 * chord
        for _ in range(60):
            b = 0.5 * (lo + hi)
            p = math.pi * (3 * (half + b) - math.sqrt((3 * half + b) * (half + 3 * b)))
            lo, hi = (b, hi) if p < shirt.neck_length_m else (lo, b)
        return 2 * b

    d = head.head.diameter_m  # the collar's clearance past the head, each side:
    assert (across(s.stretch * a) - d) / 2 < 0.005 < 0.01 < (across(opening) - d) / 2


@pytest.mark.parametrize(("lift", "out"), [(0.10, 0.05), (0.0, 0.08)])
def test_the_release_opens_both_hands_then_moves_them_up_and_out_by_the_set_amounts(lift, out):
    from types import SimpleNamespace

    from clothlab.protocols.baselines.dressing import StrategyDressing

    s = StrategyDressing()
    s.release_lift_m, s.release_out_m = lift, out
    hands = {m: SimpleNamespace(closed=True) for m in ("left", "right")}
    tools = {"left": np.array([-0.08, -0.05, 0.85]), "right": np.array([0.08, -0.05, 0.85])}
    calls = []
    episode = SimpleNamespace(
        hands=hands,
        open=lambda m: (calls.append(("open", m)), setattr(hands[m], "closed", False)),
        move=lambda poses: calls.append(("move", poses)),
        wait=lambda t: calls.append(("wait", t)),
    )
    trial = SimpleNamespace(
        episode=episode, observe=lambda: SimpleNamespace(tool_positions_m=tools)
    )
    s._release(trial)
    assert [c[0] for c in calls] == ["open", "open", "move", "wait"]
    poses = calls[2][1]
    for m, sign in (("left", -1.0), ("right", 1.0)):
        np.testing.assert_allclose(poses[m].position_m - tools[m], [sign * out, 0.0, lift])


def test_the_opening_is_ready_when_both_halves_are_free_enough_and_balanced_if_asked():
    from clothlab.protocols.baselines.dressing import StrategyDressing

    s = StrategyDressing()
    assert s.opening_ready(0.27, 0.86)  # the default takes a lopsided opening
    assert not s.opening_ready(0.20, 0.90)
    s.free_balance = 0.3
    assert not s.opening_ready(0.27, 0.86)
    assert s.opening_ready(0.45, 0.60) and not s.opening_ready(0.20, 0.30)


@pytest.mark.parametrize("reach", [0.03, 0.06])
def test_the_centring_stays_within_its_range_of_the_heads_axis(reach):
    """A head whose -y half never frees: the team keeps moving to -y, up to the range, no more."""
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.baselines.dressing import StrategyDressing

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m))
    s = StrategyDressing()
    s.wiggle_m, s.centre_range_m, s.dressing_steps = 0.0, reach, 12
    goes = []
    s._go = lambda trial, centre, opening, yaw: goes.append(np.array(centre, float))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._retreat = lambda trial, hover: None
    s._forces = lambda trial, obs=None: {"left": np.zeros(3), "right": np.zeros(3)}
    s._too_strong = lambda trial, obs=None: False
    s._free_halves = lambda obs, head, yaw: (0.0, 0.6)
    s._rim_cloth = lambda obs, head, yaw: [1.0, 0.5]
    s._ring_offset = lambda trial, h: np.zeros(2)  # recorded, never read by this rule
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        observe=lambda: None,
        episode=SimpleNamespace(event=lambda kind, **d: None, wait=lambda t: None),
    )
    hover = s._hover_height(head, shirt, 0.73)
    assert not s._attempt(trial, head, 0.73, hover, np.random.default_rng(0))  # out of time
    dy = np.array([c[1] for c in goes]) - head.xy_m[1]
    assert dy.min() == pytest.approx(-reach) and dy.max() <= 1e-12


def test_the_ring_offset_is_the_rings_area_centroid_off_the_axis_or_its_outlines():
    from clothlab.protocols.baselines.dressing import ring_offset

    t = np.linspace(0.0, 2.0 * np.pi, 40, endpoint=False)
    # a 6 cm ring centred at (0.01, -0.02) off an axis at (0.2, 0.1), its vertices crowded on
    # one side: the area centroid ignores the crowding, a vertex mean would not
    t = np.r_[t, np.linspace(0.0, 0.5, 30)]
    t.sort()
    ring = np.c_[0.21 + 0.06 * np.cos(t), 0.08 + 0.06 * np.sin(t), np.full(t.size, 0.9)]
    pos = np.vstack([np.zeros((5, 3)), ring])
    idx = np.arange(5, 5 + len(t))
    np.testing.assert_allclose(ring_offset(pos, idx, (0.2, 0.1)), [0.01, -0.02], atol=2e-4)
    assert np.linalg.norm(ring[:, :2].mean(0) - [0.21, 0.08]) > 0.01
    flat = np.c_[np.linspace(0, 1, 4), np.zeros(4), np.zeros(4)]  # zero area: the outline's
    np.testing.assert_allclose(ring_offset(flat, range(4), (0.0, 0.0)), [0.5, 0.0])
    # a folded ring seen from above: a figure eight whose lobes almost cancel in signed area
    # (one 2 % larger); the shoelace centroid lands metres off, the outline's at its middle
    t = np.linspace(0.0, 2.0 * np.pi, 48, endpoint=False)
    lobe = np.where(np.sin(t) > 0, 1.02, 1.0)
    eight = np.c_[0.1 + 0.08 * np.sin(t) * lobe, 0.2 + 0.03 * np.sin(2 * t), np.zeros(t.size)]
    x, y = eight[:, 0], eight[:, 1]
    area = 0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum()
    assert 0 < abs(area) < 1e-4  # all but cancelled
    np.testing.assert_allclose(ring_offset(eight, range(t.size), (0.1, 0.2)), [0.0, 0.0],
                               atol=0.002)  # fmt: skip


def test_the_ring_oracle_steers_the_team_onto_the_ring_and_goes_down_when_centred():
    """A ring that follows the team 1:1 from a 4 cm, −3 cm offset: the team corrects y only.

    Along the formation the hands hold the ring's ends: its x offset stays, the hands stay
    symmetric about the head, and the opening counts as found once y is centred.
    """
    from types import SimpleNamespace

    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.baselines.dressing import StrategyDressing

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m))
    s = StrategyDressing()
    s.steer_by, s.wiggle_m, s.centre_range_m = "ring_oracle", 0.0, 0.06
    state = {"centre": np.array([*head.xy_m, 1.0])}

    def go(trial, centre, opening, yaw):
        state["centre"] = np.array(centre, float)

    s._go = go
    s._approach = s._go  # the first move to the pre-position, as any other
    s._retreat = lambda trial, hover: None
    s._forces = lambda trial, obs=None: {"left": np.zeros(3), "right": np.zeros(3)}
    s._too_strong = lambda trial, obs=None: False
    s._free_halves = lambda obs, head, yaw: (0.0, 0.0)  # the free-area rule would never go down
    s._rim_cloth = lambda obs, head, yaw: [1.0, 1.0]
    s._ring_offset = lambda trial, h: state["centre"][:2] - np.asarray(h.xy_m) + [0.04, -0.03]
    descended = []
    s._descend = lambda trial, h, table_z, centre, rng: descended.append(centre.copy()) or True
    events = []
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        observe=lambda: None,
        episode=SimpleNamespace(event=lambda kind, **d: events.append((kind, d)),
                                wait=lambda t: None),
    )  # fmt: skip
    hover = s._hover_height(head, shirt, 0.73)
    assert s._attempt(trial, head, 0.73, hover, np.random.default_rng(0))
    found = [d for k, d in events if k == "opening_found"]
    assert len(found) == 1 and len(descended) == 1
    # the team stands where the ring sits over the axis across the formation: 3 cm to +y of the
    # head, and still over it in x
    np.testing.assert_allclose(descended[0][:2] - head.xy_m, [0.0, 0.03], atol=0.0101)
    assert descended[0][0] == pytest.approx(head.xy_m[0], abs=1e-12)
    offsets = [d["ring_offset_m"] for k, d in events if k == "centring"]
    assert np.hypot(*offsets[0]) == pytest.approx(0.05) and abs(offsets[-1][1]) <= 0.01
    assert offsets[-1][0] == pytest.approx(0.04)


def _head_picture(cloth_band_y, radius=0.05, mpp=0.002):
    """A top view of the head at the origin with a band of cloth across it (y0 ≤ y < y1)."""
    from clothlab.platform.head_scene import HEAD_BGR
    from clothlab.protocols.strategy import Observation

    img = np.full((200, 200, 3), 235, np.uint8)
    origin = (-0.2, 0.2)
    rows, cols = np.mgrid[0:200, 0:200]
    x, y = origin[0] + (cols + 0.5) * mpp, origin[1] - (rows + 0.5) * mpp
    img[np.hypot(x, y) < 0.10] = (200, 130, 50)  # the shirt round the head
    disc = np.hypot(x, y) < radius
    img[disc] = HEAD_BGR
    if cloth_band_y is not None:
        y0, y1 = cloth_band_y
        img[disc & (y >= y0) & (y < y1)] = (200, 130, 50)  # cloth lying on the head
    return Observation(0.0, img, mpp, origin, {}, {}, {})


def test_the_cloth_on_the_head_is_located_in_the_picture():
    from clothlab.protocols.baselines.vision import head_cloth_centroid

    offset, seen = head_cloth_centroid(_head_picture((-0.03, -0.01)), (0.0, 0.0), 0.05)
    assert offset[1] == pytest.approx(-0.02, abs=0.002)  # the band's middle
    assert offset[0] == pytest.approx(0.0, abs=0.002)  # it spans the head in x
    band = np.sqrt(0.05**2 - 0.02**2) * 0.02 * 2 / (np.pi * 0.05**2)  # ≈ the band's share
    assert 1.0 - seen == pytest.approx(band, rel=0.1)
    # moving the head's known position moves the estimate with it
    shifted, _ = head_cloth_centroid(_head_picture((-0.03, -0.01)), (0.0, -0.004), 0.04)
    assert shifted[1] == pytest.approx(-0.016, abs=0.002)
    none, seen = head_cloth_centroid(_head_picture(None), (0.0, 0.0), 0.05)
    assert none is None and seen == pytest.approx(1.0)
    covered, seen = head_cloth_centroid(_head_picture((-1.0, 1.0)), (0.0, 0.0), 0.05)
    assert seen == 0.0 and np.allclose(covered, 0.0, atol=0.002)


def _centring_trial(shirt, picture):
    """A stand-in trial for ``_attempt``: its pictures come from ``picture()``; events kept."""
    from types import SimpleNamespace

    events = []
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(garment=lambda: shirt),
        observe=picture,
        episode=SimpleNamespace(event=lambda kind, **d: events.append((kind, d)),
                                wait=lambda t: None),
    )  # fmt: skip
    return trial, events


def test_the_cloth_centroid_steering_centres_the_opening_from_the_picture():
    """Cloth on the head that follows the team 1:1 from 2 cm to −y: the team corrects it.

    The cloth band is the picture of a ring ``cloth_gain`` times farther off than its centroid;
    while the head is hidden the team goes down without moving sideways.
    """
    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.baselines.dressing import StrategyDressing

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m),
                            xy_m=(0.0, 0.0))  # fmt: skip
    s = StrategyDressing()
    s.steer_by, s.wiggle_m, s.centre_range_m, s.cloth_gain = "cloth_centroid", 0.0, 0.06, 2.0
    state = {"centre": np.array([0.0, 0.0, 1.0])}
    first = head.planes(0.73)["crown"] + 0.5 * shirt.front_drop_m  # the first centring step

    def go(trial, centre, opening, yaw):
        state["centre"] = np.array(centre, float)

    def picture():
        if state["centre"][2] > first - 0.015:  # the way down and two steps see no head
            return _head_picture((-1.0, 1.0))
        ring_y = state["centre"][1] - 0.02
        c = ring_y / s.cloth_gain
        return _head_picture((c - 0.01, c + 0.01))

    s._go = go
    s._approach = s._go  # the first move to the pre-position, as any other
    s._retreat = lambda trial, hover: None
    s._forces = lambda trial, obs=None: {"left": np.zeros(3), "right": np.zeros(3)}
    s._too_strong = lambda trial, obs=None: False
    # the simulated ring, far off to +x −y: recorded for the analysis, never steered by
    s._ring_offset = lambda trial, h: np.array([0.5, -0.5])
    descended = []
    s._descend = lambda trial, h, table_z, centre, rng: descended.append(centre.copy()) or True
    trial, events = _centring_trial(shirt, picture)
    hover = s._hover_height(head, shirt, 0.73)
    assert s._attempt(trial, head, 0.73, hover, np.random.default_rng(0))
    steps = [d for k, d in events if k == "centring"]
    assert steps[0]["head_seen"] == 0.0 and steps[1]["y_m"] == pytest.approx(0.0)  # no move
    assert len(descended) == 1
    np.testing.assert_allclose(descended[0][1], 0.02, atol=0.0101)  # the ring over the axis
    assert steps[-1]["cloth_offset_m"] is not None and steps[-1]["head_seen"] > 0.5
    assert all(d["ring_offset_m"] == [0.5, -0.5] for d in steps)  # the truth, for analysis


def test_an_unknown_steering_rule_is_refused():
    from types import SimpleNamespace

    from clothlab.errors import ConfigError
    from clothlab.protocols.baselines.dressing import StrategyDressing

    s = StrategyDressing()
    s.steer_by = "psychic"
    trial = SimpleNamespace(
        knowledge=SimpleNamespace(head=lambda: None, garment=lambda: None),
        episode=SimpleNamespace(spawn_rng=lambda: None,
                                world=SimpleNamespace(cfg=SimpleNamespace(
                                    table=SimpleNamespace(height_m=0.73)))),
        start="pg2",
    )  # fmt: skip
    with pytest.raises(ConfigError, match="steer_by"):
        s.run(trial)


def test_the_pull_opens_wider_only_where_the_hands_would_not_get_down_otherwise():
    """``pull_stretch_max``: round the small head the pull keeps ``stretch``; round the big one
    it takes the narrowest formation whose hands clear the head down to the pull's depth."""
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    s, a, z = _without_floor_steps(), 0.154, 0.60
    s.floor_pull_m = 0.05
    small, big = (HeadPlacementCfg(HeadCfg(k, 0.4175), crown_height_m=0.38) for k in ("sh", "bh"))
    assert type(s).pull_stretch_max == 1.40  # the baseline's default; the helper turns it off
    assert s._pull_opening(big, z, big.xy_m, a) == pytest.approx(s.stretch * a)
    s.pull_stretch_max = 1.40
    assert s._pull_opening(small, z, small.xy_m, a) == pytest.approx(s.stretch * a)
    wide = s._pull_opening(big, z, big.xy_m, a)
    depth = big.planes(z)["cut"] - s.floor_pull_m
    assert s.stretch * a < wide < s.pull_stretch_max * a
    assert s._lowest(big, z, big.xy_m, wide) <= depth + 1e-9
    assert s._lowest(big, z, big.xy_m, wide - 0.01 * a) > depth  # the narrowest that does
    s.pull_stretch_max, s.floor_pull_m = 1.20, 0.05  # none reaches: the one that gets lowest
    low = s._pull_opening(big, z, big.xy_m, a)
    assert low == pytest.approx(1.20 * a)


def test_the_descent_goes_no_lower_than_its_bound_under_the_cut_off_the_heads_axis():
    """Off the axis the hands clear the head down to the table; the descent stops
    ``descent_below_cut_m`` under the cut. On the axis the hands' own floor is higher."""
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    s, z = _without_floor_steps(), 0.60
    head = HeadPlacementCfg(HeadCfg("sh", 0.4175), crown_height_m=0.38)
    cut = head.planes(z)["cut"]
    aside = (head.xy_m[0], head.xy_m[1] + 0.045)  # the free-area rule's 4.4 cm of that trial
    assert s._lowest(head, z, aside, 0.139) == pytest.approx(z, abs=0.006)  # down to the table
    assert s._descent_floor(head, z, aside, 0.139) == pytest.approx(cut - s.descent_below_cut_m)
    narrow = 0.90 * 0.154  # on the axis, a formation whose hands stop above the bound
    assert s._descent_floor(head, z, head.xy_m, narrow) == s._lowest(head, z, head.xy_m, narrow)
    assert s._lowest(head, z, head.xy_m, narrow) > cut - s.descent_below_cut_m


@pytest.mark.parametrize("step", ["sweep", "twist"])
def test_off_the_axis_the_floor_steps_stop_where_a_hand_would_meet_the_head(step):
    """A team 4.4 cm off the axis, 5 cm under the small head's cut (where the free-area rule
    left it in a measured trial): the sweep towards the axis and the twist go only as far as
    both hands stay ``clearance_m`` from the head, and say so."""
    from types import SimpleNamespace

    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg

    s, z = _without_floor_steps(), 0.60
    s.floor_sweep_m, s.floor_twist_rad = (0.05, 0.0) if step == "sweep" else (0.0, 0.25)
    head = HeadPlacementCfg(HeadCfg("sh", 0.4175), crown_height_m=0.38)
    centre = np.array([head.xy_m[0], head.xy_m[1] + 0.044, head.planes(z)["cut"] - 0.05])
    opening = 0.139
    assert s._hand_gap(head, z, centre, opening, 0.0) >= s.clearance_m  # where it stands
    poses, events = [], []
    s._go = lambda trial, c, o, yaw: poses.append((np.array(c, float), o, yaw))
    s._approach = s._go  # the first move to the pre-position, as any other
    s._too_strong = lambda trial: False
    trial = SimpleNamespace(episode=SimpleNamespace(
        event=lambda kind, **d: events.append((kind, d)), wait=lambda t: None))  # fmt: skip
    run = s._sweep if step == "sweep" else s._twist
    assert run(trial, head, z, centre, opening)
    assert any(kind == "floor_step_limited" for kind, _ in events)
    for c, o, yaw in poses:
        assert s._hand_gap(head, z, c, o, yaw) >= s.clearance_m
    if step == "sweep":  # it went the free way in full, and towards the axis not all the way
        ys = [c[1] - centre[1] for c, _, _ in poses]
        assert max(ys) == pytest.approx(0.05) and min(ys) > -0.05 + 1e-9
    # unchecked, the same steps would have reached the head
    toward = centre + np.array([0.0, -0.05, 0.0])
    gaps = [s._hand_gap(head, z, toward, opening, 0.0), s._hand_gap(head, z, centre, opening, 0.25),
            s._hand_gap(head, z, centre, opening, -0.25)]  # fmt: skip
    assert min(gaps) < s.clearance_m


def test_the_camera_baseline_is_the_baseline_with_the_cloth_centroid_steering():
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.protocols.strategies import get_strategy

    camera = get_strategy("dressing-camera")
    assert issubclass(camera, StrategyDressing)
    assert (StrategyDressing.steer_by, camera.steer_by) == ("free_area", "cloth_centroid")
    own = {k for k in vars(camera) if not k.startswith("_")}
    assert own == {"name", "description", "steer_by"}  # everything else is the baseline's


def test_the_blind_ablation_is_the_baseline_without_the_centring():
    from clothlab.protocols.baselines.dressing import STEER_BY, StrategyDressing
    from clothlab.protocols.strategies import get_strategy

    blind = get_strategy("dressing-blind")
    assert issubclass(blind, StrategyDressing) and blind.steer_by == "none" in STEER_BY
    own = {k for k in vars(blind) if not k.startswith("_")}
    assert own == {"name", "description", "steer_by"}  # everything else is the baseline's


def test_without_the_centring_the_team_goes_down_at_the_first_step_where_it_is():
    """``steer_by = "none"``: the picture (the head hidden under cloth, which the free-area rule
    would step down from) is taken and recorded, the team neither moves sideways nor steps
    down, and the descent starts from there."""
    from clothlab.cloth.tshirt import get_tshirt
    from clothlab.platform.head import HeadCfg
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.protocols.strategies import get_strategy

    shirt = get_tshirt("hm-s")
    head = HeadPlacementCfg(head=HeadCfg(size="sh", neck_length_m=shirt.neck_length_m),
                            xy_m=(0.0, 0.0))  # fmt: skip
    s = get_strategy("dressing-blind")()
    moves = []
    s._go = lambda trial, centre, opening, yaw: moves.append(np.array(centre, float))
    s._approach = s._go
    s._retreat = lambda trial, hover: None
    s._forces = lambda trial, obs=None: {"left": np.zeros(3), "right": np.zeros(3)}
    s._too_strong = lambda trial, obs=None: False
    s._ring_offset = lambda trial, h: np.array([0.0, -0.03])
    s._opening_offset = lambda *a: pytest.fail("the blind ablation reads no opening offset")
    descended = []
    s._descend = lambda trial, h, table_z, centre, rng: descended.append(centre.copy()) or True
    trial, events = _centring_trial(shirt, lambda: _head_picture((-1.0, 1.0)))
    hover = s._hover_height(head, shirt, 0.73)
    assert s._attempt(trial, head, 0.73, hover, np.random.default_rng(0))
    steps = [d for k, d in events if k == "centring"]
    assert len(steps) == 1 and steps[0]["ring_offset_m"] == [0.0, -0.03]
    assert [k for k, _ in events].count("opening_found") == 1
    assert len(descended) == 1
    np.testing.assert_allclose(descended[0], moves[-1])  # from where the way down ended
    np.testing.assert_allclose(descended[0][:2], head.xy_m, atol=1e-9)  # over the known axis


def test_the_first_move_goes_up_then_across_without_widening_the_collar():
    """MAN's first move from a hold: straight up, then straight across, the hands in step, so
    their distance never exceeds its value at either end of a line; out of reach, the joint
    move stands in."""
    from types import SimpleNamespace

    from clothlab.errors import UnreachableError
    from clothlab.protocols.baselines.dressing import StrategyDressing

    s = StrategyDressing()
    held = {"left": np.array([0.017, -0.28, 1.29]), "right": np.array([0.138, -0.28, 1.164])}
    centre, opening = np.array([0.0, -0.05, 1.475]), 1.05 * 0.154
    paths, events, goes = [], [], []
    episode = SimpleNamespace(move_path=paths.append,
                              event=lambda kind, **d: events.append(kind))  # fmt: skip
    trial = SimpleNamespace(observe=lambda: SimpleNamespace(tool_positions_m=held),
                            episode=episode)  # fmt: skip
    s._go = lambda trial, c, o, yaw: goes.append(c)
    s._approach(trial, centre, opening, 0.0)
    (path,) = paths
    pts = {m: np.array([p.position_m for p in poses]) for m, poses in path.items()}
    n = s.approach_points
    assert all(len(p) == 2 * n for p in pts.values()) and not goes
    for m, p in pts.items():
        np.testing.assert_allclose(p[:n, :2], np.tile(held[m][:2], (n, 1)))  # up first
        np.testing.assert_allclose(p[n - 1 :, 2], centre[2])  # then across at the height
        np.testing.assert_allclose(p[-1], s._formation(centre, opening, 0.0)[m].position_m)
    gap = np.linalg.norm(pts["right"] - pts["left"], axis=1)
    ends = [np.linalg.norm(held["right"] - held["left"]), gap[n - 1], gap[-1]]
    assert gap.max() <= max(ends) + 1e-12
    assert s._commanded is not None and s._commanded[1] == opening

    def unreachable(paths):
        raise UnreachableError("path waypoint 3 unreachable for right")

    episode.move_path = unreachable
    s._approach(trial, centre, opening, 0.0)
    assert events == ["approach_joint_space"] and len(goes) == 1


@pytest.mark.parametrize(
    ("reach_x", "expected", "moved"),
    [(9.0, 0.50, False), (0.30, 0.30, True), (-1.0, 0.50, False)],  # all, up to 0.30, none
)
def test_the_pile_is_pinched_nearest_its_middle_where_the_left_hand_reaches(
    monkeypatch, reach_x, expected, moved
):
    """cr's GR1: the middle of the seen shirt if the hand reaches it, else the reachable pixel
    nearest it (the pinch, the pose above it and the carry's lift must be), else the middle."""
    from types import SimpleNamespace

    from clothlab.protocols.baselines import vision
    from clothlab.protocols.baselines.dressing import StrategyDressing

    seen = np.c_[np.linspace(0.0, 1.0, 101), np.zeros(101)]  # a strip of pixels, middle 0.5
    monkeypatch.setattr(vision, "cloth_points", lambda obs: seen)
    s, events, asked = StrategyDressing(), [], []

    def reachable(poses):
        (p,) = poses.values()
        asked.append(p)
        return p[0] <= reach_x + 1e-9

    trial = SimpleNamespace(
        observe=lambda: None,
        grasp_poses=lambda points: dict(points),
        episode=SimpleNamespace(reachable=reachable,
                                event=lambda kind, **d: events.append((kind, d))),
    )  # fmt: skip
    xy = s._pile_point(trial, 0.8)
    assert xy[0] == pytest.approx(expected, abs=1.0 / s.pile_reach_tries + 0.01)
    assert any(kind == "pile_point_in_reach" for kind, _ in events) == moved
    lift = 0.8 - s.pile_pinch_height_m + s.carry_lift_m  # the carry's first waypoint
    heights = {round(float(p[2]), 6) for p in asked}
    assert heights <= {0.8, round(0.8 + s.approach_m, 6), round(lift, 6)}
    assert round(lift, 6) in heights
    assert len(asked) <= 3 * (s.pile_reach_tries + 1)


def test_the_force_guard_acts_on_measured_forces_only():
    """An unconverged solve's reading is no measurement: the guard neither restarts on one nor
    keeps one, even before the trial's first measurement (until 2026-12-24 night the first
    reading of a trial was kept whatever it was, and a 42 N unconverged one restarted an ft
    trial three times)."""
    from clothlab.protocols.baselines.dressing import StrategyDressing
    from clothlab.protocols.strategy import Observation

    def obs(newtons: float, converged: bool) -> Observation:
        f = {"left": np.array([0.0, 0.0, newtons]), "right": np.zeros(3)}
        return Observation(0.0, None, 0.002, (0.0, 0.0), {}, {}, f, converged, f)

    class Trial:
        def __init__(self, readings):
            self.readings = list(readings)

        def observe(self):
            return self.readings.pop(0)

    s = StrategyDressing()
    s._last_forces = None
    readings = [(42.0, False), (30.0, False), (3.0, True), (50.0, False), (20.0, True)]
    trial = Trial(obs(*r) for r in readings)
    assert not s._too_strong(trial)  # no measurement yet: nothing to act on
    assert s._forces(trial) is None
    assert not s._too_strong(trial)  # 3 N measured
    assert not s._too_strong(trial)  # 50 N unconverged: the 3 N stays
    assert s._last_forces["left"][2] == pytest.approx(3.0)
    assert s._too_strong(trial)  # 20 N measured: over the 15 N limit


@pytest.mark.parametrize(("slips_after", "attempts"), [(1, 1), (2, 2), (None, 3)])
def test_man_ends_when_both_grasps_have_slipped(slips_after, attempts):
    """A restart needs the shirt in the hands: once both grippers hold nothing (both grasps
    slipped), MAN ends instead of running the remaining attempts with empty hands (a [sh] cr
    trial ran 58 s of simulated time so, 2026-12-24)."""
    import contextlib
    from types import SimpleNamespace

    from clothlab.protocols.baselines.dressing import StrategyDressing

    events, tried, released = [], [], []
    holding = {"left": True, "right": True}
    head = SimpleNamespace(planes=lambda z: {"crown": 1.0})
    episode = SimpleNamespace(
        event=lambda kind, **d: events.append(kind),
        spawn_rng=lambda: np.random.default_rng(0),
        world=SimpleNamespace(cfg=SimpleNamespace(table=SimpleNamespace(height_m=0.6))),
    )
    trial = SimpleNamespace(
        start="pg2", episode=episode,
        knowledge=SimpleNamespace(head=lambda: head, garment=lambda: None),
        phase=lambda name, segment: contextlib.nullcontext(),
        observe=lambda: SimpleNamespace(holding=dict(holding)),
    )  # fmt: skip

    def attempt(trial, head, table_z, hover, rng):
        tried.append(1)
        if slips_after is not None and len(tried) >= slips_after:
            holding.update(left=False, right=False)  # both grasps slipped in this attempt
        return False  # every attempt restarts

    s = StrategyDressing()
    s._hover_height = lambda head, shirt, table_z: 1.5
    s._attempt, s._release = attempt, lambda trial: released.append(1)
    s.run(trial)
    assert len(tried) == attempts and released == [1]
    assert ("grasps_lost" in events) == (slips_after is not None)
