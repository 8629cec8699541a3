"""The robot core's tick compiled (numba), row by row.

`modular_tick` carries out `RobotBatch.act`'s tick order (sense, stage
bookkeeping, close / learn / decide / begin for the rows whose stage begins,
steer, control) in one loop over the rows, for the modular method (float
arithmetic), the random and the dynamic-window methods. Rows are independent
(each has its own stage book, learner tables and draws), so running a row's
whole tick before the next row's gives what the array code gives. For the
other methods `sense_tick` and `steer_tick` run the parts before and after
the stages, which stay in numpy (`swarm_rl.compiled.TwoPassCore`).

Every floating-point expression is the numpy path's, operation for operation
and in the same order: IEEE-754 double without fast-math, so LLVM fuses no
multiply and add (as in `sim_world.kernels`); the sums numpy reduces pairwise
(8 accumulators over a contiguous axis of 8) are written out pairwise, the
ones it adds sequentially are added in sequence. `atan2` and `log` are
`swarm_contracts.fmath`'s series, for one scalar. `bench/digest.py --check`
and `test/robot/test_robot_core_paths.py` check the bits against the numpy path.

The compiled cache lives beside this file (``cache=True``); `tools/setup.sh`
fills it at install (`warm_up`). numba checks a cache against the time stamp
of the cached function's own file only: the kernels are one module for that
reason, and the fmath constants they read (frozen into the compiled code) call
for touching this file, or clearing ``__pycache__/kernels.*``, when fmath's
series change. `swarm_rl.fixedpoint.kernels.fixed_tick` (the fixed-point
modular method's tick) inlines this module's sensing, stage book (`_close`,
`_begin`) and steering: a change here calls for clearing its cache too
(``swarm_rl/fixedpoint/__pycache__/kernels.*``; `tools/setup.sh` does).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from swarm_contracts import fmath
from swarm_contracts.types import (
    KIND_ROBOT,
    KIND_WALL,
    LED_AVOIDING,
    LED_CARRYING,
    LED_SEARCHING,
    SENSORS,
)

from .encodings import (
    BONUS_STD,
    C_ENDS_FORAGING,
    CLEAR_SECTOR,
    CREDIT_EXECUTED,
    END_CLEAR,
    REWARD_DELTA,
    REWARD_EI,
    REWARD_OMEGA,
    STATE_EXTENDED,
    TICK_MODULAR,
    TICK_RANDOM,
)

__all__ = ["atan2", "log", "modular_tick", "sense_tick", "steer_tick", "warm_up"]

STEP = np.pi / 4.0  # swarm_rl.states.STEP
_PI = np.pi
_TWO_PI = 2.0 * np.pi
_NAN = np.nan
_INF = np.inf
_ATAN_SERIES = np.array(fmath._ATAN_SERIES)
_LOG_SERIES = np.array(fmath._LOG_SERIES)
_BIG = np.finfo(np.float64).max  # np.nan_to_num's value for inf

# the float parameters `fp` of modular_tick, by index
(
    F_DT,
    F_WANDER_P,
    F_TWO_WANDER,
    F_WANDER,
    F_TWO_SPREAD,
    F_SPREAD,
    F_TURN_LIMIT,
    F_GAIN,
    F_W_MAX,
    F_CRUISE,
    F_RATE,
    F_EXPLORATION,
    F_ALPHA,
    F_BETA,
) = range(14)  # and F_CLEARANCE
# the integer parameters `ip`, by index: counts of ticks, a flag, and the settings'
# codes (`swarm_rl.encodings`), the method's branch `TICK_*` (ip[I_METHOD]) among them
(
    I_ACTION_TICKS,
    I_ESCAPE_TICKS,
    I_AVOID_END,
    I_COLLISION_ENDS,
    I_STATE,
    I_BONUS_SCALE,
    I_CREDIT,
    I_REWARD,
    I_PER_TIME,
    I_CLEAR_VOTE,
    I_METHOD,
) = range(11)
F_CLEARANCE = 14  # avoidance.dynamic_window_clearance, m
_DW_ORDER = np.array([0, 1, 7, 2, 6, 3, 5, 4])  # swarm_rl.actions: nearest straight ahead first
# columns of StageBook.previous (swarm_rl.stages)
_FULL, _ACTION, _GREEDY, _N = 2 * SENSORS, 2 * SENSORS + 1, 2 * SENSORS + 2, 2 * SENSORS + 3


@njit(cache=True, inline="always")
def atan2(y: float, x: float) -> float:
    """fmath.atan2 for one pair of floats, the same operations (rad in [-pi, pi])."""
    ax, ay = abs(x), abs(y)
    swap = ay > ax
    num, den = (ax, ay) if swap else (ay, ax)
    t = num / den if den > 0.0 else 0.0
    far = t > fmath._TAN_15
    u = (t * fmath._SQRT3 - 1.0) / (t + fmath._SQRT3) if far else t
    z = u * u
    p = _ATAN_SERIES[0]
    for k in range(1, len(_ATAN_SERIES)):
        p = p * z + _ATAN_SERIES[k]
    a = u + u * z * p
    if far:
        a = fmath._SIXTH_PI + a
    if swap:
        a = fmath._HALF_PI - a
    if x < 0.0:
        a = fmath._PI - a
    return math.copysign(a, y)


@njit(cache=True, inline="always")
def log(x: float) -> float:
    """fmath.log for one finite x > 0, the same operations (the UCB1 counts' log n)."""
    m, e = math.frexp(x)
    if m < fmath._SQRT_HALF:
        m = m + m
        e -= 1
    ef = float(e)
    f = m - 1.0
    s = f / (m + 1.0)
    z = s * s
    p = _LOG_SERIES[0]
    for k in range(1, len(_LOG_SERIES)):
        p = p * z + _LOG_SERIES[k]
    log_m = (s + s) + s * z * p
    return ef * fmath._LN2_HI + (log_m + ef * fmath._LN2_LO)


@njit(cache=True, inline="always")
def _wrap(angle: float) -> float:
    """(angle + pi) % 2 pi - pi with numpy's float remainder (fmod, then the sign fix)."""
    x = angle + _PI
    mod = np.fmod(x, _TWO_PI)
    if mod != 0.0:
        if mod < 0.0:
            mod += _TWO_PI
    else:
        mod = 0.0
    return mod - _PI


@njit(cache=True, inline="always")
def _home(px: float, py: float, centres: np.ndarray) -> float:
    """Absolute heading rad from (px, py) m to the nearest base (RobotBatch._home_heading)."""
    if centres.shape[0] == 1:
        return atan2(centres[0, 1] - py, centres[0, 0] - px)
    best, bx, by = _INF, 0.0, 0.0
    for k in range(centres.shape[0]):
        dx = centres[k, 0] - px
        dy = centres[k, 1] - py
        d = dx * dx + dy * dy
        if d < best or k == 0:
            best, bx, by = d, dx, dy
    return atan2(by, bx)


@njit(cache=True, inline="always")
def _argmax_rotated(score: np.ndarray, offset: int) -> int:
    """learners.common.argmax_rotated for one row: the first maximum at or after `offset`."""
    arms = score.shape[0]
    top = score[0]  # np.maximum.reduce: a NaN wins (and then no entry equals the maximum)
    for a in range(1, arms):
        if np.isnan(top):
            break
        if np.isnan(score[a]) or score[a] > top:
            top = score[a]
    best, rank = 0, arms
    for a in range(arms):
        if score[a] == top:
            r = (a - offset) % arms
            if r < rank:
                best, rank = a, r
    return best


@njit(cache=True, inline="always")
def _choose(values, counts, b, sensor, state, offset, greedy, scale, score):
    """CTUCB1.choose for one (robot, learner, state): the arm, ties broken at `offset`."""
    arms = score.shape[0]
    if greedy:
        for a in range(arms):
            score[a] = values[b, sensor, state, a] if counts[b, sensor, state, a] > 0 else -_INF
        return _argmax_rotated(score, offset)
    total = 0
    for a in range(arms):
        total += counts[b, sensor, state, a]
    log_n = log(float(max(total, 1))) * 2.0
    for a in range(arms):
        n_a = counts[b, sensor, state, a]
        if n_a > 0:
            score[a] = math.sqrt(log_n / float(n_a)) * scale + values[b, sensor, state, a]
        else:
            score[a] = _INF
    return _argmax_rotated(score, offset)


@njit(cache=True, inline="always")
def _reward(kind, c, p, n, alpha, beta):
    """rewards.reward for one stage: C, P s and n robots."""
    if kind == REWARD_DELTA:
        return beta * p - alpha * c - float(n - 1) * (alpha + beta) * c
    if kind == REWARD_OMEGA:
        return p - c
    total = c + p
    return c / total if total > 0 else 0.0


@njit(cache=True, inline="always")
def _learn(b, prev, sample, fp, ip, values, counts, rate_min, rate_max, rate_stats):
    """CTUCB1.update of robot b with the finished stage's row `prev` and rate `sample`."""
    rate = fp[F_RATE]
    for sensor in range(SENSORS):
        state = prev[sensor]
        arm = prev[_ACTION] if ip[I_CREDIT] == CREDIT_EXECUTED else prev[SENSORS + sensor]
        old = values[b, sensor, state, arm]
        pulls = counts[b, sensor, state, arm]
        values[b, sensor, state, arm] = sample if pulls == 0 else old + rate * (sample - old)
        counts[b, sensor, state, arm] = pulls + 1
    lo, hi = rate_min[b], rate_max[b]
    rate_min[b] = lo if (lo <= sample or np.isnan(lo)) else sample
    rate_max[b] = hi if (hi >= sample or np.isnan(hi)) else sample
    if ip[I_BONUS_SCALE] == BONUS_STD:
        n = rate_stats[b, 0] + 1.0
        delta = sample - rate_stats[b, 1]
        mean = rate_stats[b, 1] + delta / n
        rate_stats[b, 2] += delta * (sample - mean)
        rate_stats[b, 0], rate_stats[b, 1] = n, mean


@njit(cache=True, inline="always")
def _scale(b, ip, exploration, rate_min, rate_max, rate_stats):
    """CTUCB1._scale of robot b times the exploration weight."""
    if ip[I_BONUS_SCALE] == BONUS_STD:
        spread = 2.0 * math.sqrt(rate_stats[b, 2] / max(rate_stats[b, 0], 1.0))
    else:
        spread = rate_max[b] - rate_min[b]
    return (spread if spread > 0 else 1.0) * exploration


@njit(cache=True, inline="always")
def _window(ranges, clearance):
    """actions.dynamic_window for one row: the free sector nearest ahead, else the widest."""
    widest, room = _DW_ORDER[0], ranges[_DW_ORDER[0]]
    for j in range(SENSORS):
        sensor = _DW_ORDER[j]
        if ranges[sensor] > clearance:
            return sensor
        if ranges[sensor] > room:
            widest, room = sensor, ranges[sensor]
    return widest


@njit(cache=True)
def _decide_modular(b, m, learning, block, u, fp, ip, weights, learner, out, work):
    """ModularMethod.decide for row b: the blocked sensors' learners vote, the council
    samples; the votes and distribution go to `work` and row m of `out`."""
    values, counts, rate_min, rate_max, rate_stats = learner
    d_sensor, d_dist = out[2], out[5]
    votes, score, fused, cdf = work
    bits = np.int64(u[4] * 16777216.0)  # the method's uniforms are columns 2..5
    scale = _scale(b, ip, fp[F_EXPLORATION], rate_min, rate_max, rate_stats)
    for i in range(SENSORS):
        votes[i] = i if ip[I_CLEAR_VOTE] == CLEAR_SECTOR else 0
        if block[i]:
            offset = (bits >> (3 * i)) & 7
            votes[i] = _choose(
                values, counts, b, i, d_sensor[m, i], offset, not learning, scale, score
            )
    for a in range(SENSORS):  # a reduction over the votes' axis: in sequence
        f = weights[votes[0], a]
        for i in range(1, SENSORS):
            f += weights[votes[i], a]
        fused[a] = f
    total = ((fused[0] + fused[1]) + (fused[2] + fused[3])) + (
        (fused[4] + fused[5]) + (fused[6] + fused[7])
    )  # numpy's pairwise sum of 8
    acc = 0.0
    for a in range(SENSORS):
        d_dist[m, a] = fused[a] / total
        acc = d_dist[m, a] if a == 0 else acc + d_dist[m, a]
        cdf[a] = acc
    target = u[5] * cdf[SENSORS - 1]
    action = 0
    for a in range(SENSORS):
        if cdf[a] <= target:
            action += 1
    action = min(action, SENSORS - 1)
    return action


@njit(cache=True, inline="always")
def _close(b, m, tick, block, heading, fp, ip, book, out):
    """The states of row b and the close of its running stage (StageBook.close), recorded in
    row m of `out`; returns valid, the reward, C in ticks, the length in ticks, the full state
    and n (the robots in collision)."""
    stage, stage_start, clear_tick, previous, totals = book
    d_sensor, d_valid, d_c, d_p, d_r = out[2], out[8], out[9], out[10], out[11]
    # the states (swarm_rl.states) and n, from the float32 readings
    full, blocked, same = 0, 0, 0
    for i in range(SENSORS):
        s = 0
        if block[i]:
            full += 1 << i
            blocked += 1
            j = (i + 1) % SENSORS
            if heading[j] == heading[i]:  # NaN where not blocked: never equal
                same += 1
            s = 1
            if ip[I_STATE] == STATE_EXTENDED:
                h = heading[i]
                h = 0.0 if np.isnan(h) else (_BIG if h > _BIG else (-_BIG if h < -_BIG else h))
                s = int(np.rint(h / STEP)) % SENSORS + 1
        d_sensor[m, i] = s
    n = 1 + blocked - same
    # close the running stage (StageBook.close)
    dt = fp[F_DT]
    valid = stage[b] > 0
    start = stage_start[b]
    length = tick - start
    c_ticks = clear_tick[b] - start if clear_tick[b] >= 0 else length
    c = c_ticks * dt
    p = (length - c_ticks) * dt
    value = _reward(ip[I_REWARD], c, p, previous[b, _N], fp[F_ALPHA], fp[F_BETA])
    if valid:
        totals[b, 0] += 1.0
        totals[b, 1] += c
        totals[b, 2] += p
        totals[b, 3] += value
    d_valid[m] = valid
    d_c[m] = c if valid else _NAN
    d_p[m] = p if valid else _NAN
    d_r[m] = value if valid else _NAN
    return valid, value, c_ticks, length, full, n


@njit(cache=True, inline="always")
def _begin(b, m, tick, full, n, action, greedy, votes, book, out):
    """Record row b's new stage in row m of `out`, then begin it (StageBook.begin)."""
    stage, stage_start, clear_tick, previous, _ = book
    d_rows, d_stage, d_sensor, d_full, d_votes, _, d_action, d_n = out[:8]
    d_rows[m] = b
    d_stage[m] = stage[b]
    d_full[m] = full
    d_action[m] = action
    d_n[m] = n
    for i in range(SENSORS):
        d_votes[m, i] = votes[i]
        previous[b, i] = d_sensor[m, i]
        previous[b, SENSORS + i] = votes[i]
    previous[b, _FULL] = full
    previous[b, _ACTION] = action
    previous[b, _GREEDY] = greedy
    previous[b, _N] = n
    stage[b] += 1
    stage_start[b] = tick
    clear_tick[b] = -1


@njit(cache=True)
def _stage(
    b, m, tick, learning, block, heading, ranges, u, fp, ip, weights, book, learner, out, work
):
    """Close, learn, decide and begin the stage of row b; its decision goes to row m of `out`."""
    previous = book[3]
    values, counts, rate_min, rate_max, rate_stats = learner
    d_dist = out[5]
    votes = work[0]
    valid, value, _, length, full, n = _close(b, m, tick, block, heading, fp, ip, book, out)
    if valid and learning and ip[I_METHOD] == TICK_MODULAR:
        utility = -value if ip[I_REWARD] == REWARD_EI else value
        sample = utility / (length * fp[F_DT]) if ip[I_PER_TIME] else utility
        _learn(b, previous[b], sample, fp, ip, values, counts, rate_min, rate_max, rate_stats)
    method = ip[I_METHOD]
    if method == TICK_MODULAR:
        action = _decide_modular(b, m, learning, block, u, fp, ip, weights, learner, out, work)
    elif method == TICK_RANDOM:  # offsets_from_uniform of the method's second uniform
        action = min(np.int64(u[3] * 8.0), SENSORS - 1)
        for a in range(SENSORS):
            d_dist[m, a] = 1.0 / SENSORS
            votes[a] = 0
    else:  # DynamicWindowMethod (actions.dynamic_window), the readings at float32
        action = _window(ranges, np.float32(fp[F_CLEARANCE]))
        for a in range(SENSORS):
            d_dist[m, a] = 1.0 if a == action else 0.0
            votes[a] = 0
    _begin(b, m, tick, full, n, action, 0 if method == TICK_RANDOM else 1, votes, book, out)
    return action * STEP


@njit(cache=True, inline="always")
def _sense(b, tick, ranges, kinds, radius, ip, avoiding, avoid_end, clear_tick, block, wall):
    """Steps 1-2 of row b: blocked sensors and walls (8,) bool, the action's end, C's end.

    Returns whether row b begins a stage.
    """
    any_block = False
    for i in range(SENSORS):
        near = ranges[b, i] <= radius
        block[i] = near and kinds[b, i] == KIND_ROBOT
        wall[i] = near and kinds[b, i] == KIND_WALL
        any_block |= block[i]
    busy = avoiding[b] and tick < avoid_end[b]
    if ip[I_AVOID_END] == END_CLEAR:
        busy = busy and any_block
    avoiding[b] = busy
    in_collision = (any_block or busy) if ip[I_COLLISION_ENDS] == C_ENDS_FORAGING else any_block
    if clear_tick[b] < 0 and not in_collision:
        clear_tick[b] = tick
    return any_block and not busy


@njit(cache=True, inline="always")
def _steer_control(b, tick, theta, carrying, u, wall, home, fp, ip, foraging, command):
    """Steps 4-5 of row b (RobotBatch._steer, _control): the target heading and the command.

    `home` is the heading to the nearest base, rad, read only where the robot is free
    and carrying.
    """
    _, target, avoiding, _, hold_end = foraging
    linear, angular, led = command
    free = not avoiding[b] and tick >= hold_end[b]
    wander = free and u[0] < fp[F_WANDER_P] and not carrying
    turn = u[1] * fp[F_TWO_WANDER] - fp[F_WANDER]
    goal = target[b] + turn * (1.0 if wander else 0.0)
    if free and carrying:
        goal = home
    if free and (wall[0] or wall[1] or wall[7]):
        goal = theta + _PI + u[1] * fp[F_TWO_SPREAD] - fp[F_SPREAD]
        hold_end[b] = tick + ip[I_ESCAPE_TICKS]
    target[b] = _wrap(goal)
    error = _wrap(target[b] - theta)
    w_max = fp[F_W_MAX]
    angular[b] = min(max(fp[F_GAIN] * error, -w_max), w_max)
    linear[b] = fp[F_CRUISE] if abs(error) <= fp[F_TURN_LIMIT] else 0.0
    led[b] = LED_AVOIDING if avoiding[b] else (LED_CARRYING if carrying else LED_SEARCHING)


@njit(cache=True, inline="always")
def _start(pose, target, started):
    """The first tick: every target heading is the robot's heading."""
    if not started[0]:
        for b in range(pose.shape[0]):
            target[b] = pose[b, 2]
        started[0] = True


@njit(cache=True)
def modular_tick(
    tick,  # int, this observation's tick
    learning,  # bool
    ranges,  # (B, 8) float32, m
    kinds,  # (B, 8) uint8
    neighbour_heading,  # (B, 8) float64, rad (NaN where no robot)
    pose,  # (B, 3) float64: x, y m, theta rad
    carrying,  # (B,) bool
    u,  # (B, 6) this tick's uniforms
    radius,  # float32 collision radius, m
    fp,  # (15,) float64 parameters, F_*
    ip,  # (11,) int64 parameters, I_*
    centres,  # (K, 2) bases' centres, m
    weights,  # (8, 8) the council's kernel
    foraging,  # (started (1,), target (B,), avoiding (B,), avoid_end (B,), hold_end (B,))
    book,  # StageBook's (stage, stage_start, clear_tick, previous (B, 20), totals (B, 4))
    learner,  # CTUCB1's (values, counts, rate_min, rate_max, rate_stats (B or 1, 3))
    command,  # out: (linear (B,) m/s, angular (B,) rad/s, led (B,) uint8)
    out,  # out: the decisions' 12 arrays (B, ...), rows m filled in order
):
    """One tick of B robots in place (modular float, random or dynamic window, ip[I_METHOD]);
    returns M, the stages begun."""
    started, target, avoiding, avoid_end, hold_end = foraging
    _start(pose, target, started)
    block = np.empty(SENSORS, np.bool_)
    wall = np.empty(SENSORS, np.bool_)
    heading = np.empty(SENSORS)
    work = (np.empty(SENSORS, np.int64), np.empty(SENSORS), np.empty(SENSORS), np.empty(SENSORS))
    clear_tick = book[2]
    m = 0
    for b in range(pose.shape[0]):
        theta = pose[b, 2]
        starts = _sense(
            b, tick, ranges, kinds, radius, ip, avoiding, avoid_end, clear_tick, block, wall
        )
        if starts:
            for i in range(SENSORS):
                # the sensed robot's heading at float32 precision, NaN where not blocked
                h = np.float64(np.float32(neighbour_heading[b, i]))
                heading[i] = h if block[i] else _NAN
            turn = _stage(
                b,
                m,
                tick,
                learning,
                block,
                heading,
                ranges[b],
                u[b],
                fp,
                ip,
                weights,
                book,
                learner,
                out,
                work,
            )
            m += 1
            avoiding[b] = True
            avoid_end[b] = tick + ip[I_ACTION_TICKS]
            hold_end[b] = tick
            target[b] = _wrap(theta + turn)
        homing = carrying[b] and not avoiding[b] and tick >= hold_end[b]
        home = _home(pose[b, 0], pose[b, 1], centres) if homing else 0.0
        _steer_control(b, tick, theta, carrying[b], u[b], wall, home, fp, ip, foraging, command)
    return m


@njit(cache=True)
def sense_tick(tick, ranges, kinds, pose, radius, ip, centres, foraging, clear_tick, masks, home):
    """Pass 1 of the other methods' tick (their stage runs in numpy between the passes).

    ranges (B, 8) float32 m, kinds (B, 8) uint8, pose (B, 3); fills `masks`
    (blocked (B, 8), wall (B, 8), starts (B,) bool) and `home` (B,) rad, the
    heading to each robot's nearest base; returns M, the rows beginning a stage.
    """
    started, target, avoiding, avoid_end, _ = foraging
    _start(pose, target, started)
    block, wall, starts = masks
    m = 0
    for b in range(pose.shape[0]):
        starts[b] = _sense(
            b, tick, ranges, kinds, radius, ip, avoiding, avoid_end, clear_tick, block[b], wall[b]
        )
        if starts[b]:
            m += 1
        home[b] = _home(pose[b, 0], pose[b, 1], centres)
    return m


@njit(cache=True)
def steer_tick(tick, pose, carrying, u, wall, home, fp, ip, foraging, command):
    """Pass 2 of the other methods' tick: steer and control every row (see `sense_tick`)."""
    for b in range(pose.shape[0]):
        _steer_control(
            b, tick, pose[b, 2], carrying[b], u[b], wall[b], home[b], fp, ip, foraging, command
        )


def warm_up() -> None:
    """Compile the kernels (or load them from the cache) for the types a batch passes."""
    b = 2
    ranges = np.full((b, 8), np.inf, dtype=np.float32)
    kinds = np.zeros((b, 8), dtype=np.uint8)
    pose, carrying, u = np.zeros((b, 3)), np.zeros(b, dtype=bool), np.zeros((b, 6))
    fp, ip, centres = np.ones(15), np.zeros(11, dtype=np.int64), np.zeros((1, 2))
    i8 = np.int64
    foraging = (
        np.zeros(1, bool),
        np.zeros(b),
        np.zeros(b, bool),
        np.zeros(b, i8),
        np.zeros(b, i8),
    )
    book = (
        np.zeros(b, i8),
        np.zeros(b, i8),
        np.zeros(b, i8),
        np.zeros((b, 20), i8),
        np.zeros((b, 4)),
    )
    learner = (
        np.zeros((b, 8, 2, 8)),
        np.zeros((b, 8, 2, 8), i8),
        np.zeros(b),
        np.zeros(b),
        np.zeros((b, 3)),
    )
    command = (np.zeros(b), np.zeros(b), np.zeros(b, np.uint8))
    radius = np.float32(0.04)
    modular_tick(
        0,
        True,
        ranges,
        kinds,
        np.zeros((b, 8)),
        pose,
        carrying,
        u,
        radius,
        fp,
        ip,
        centres,
        np.ones((8, 8)),
        foraging,
        book,
        learner,
        command,
        decision_buffers(b),
    )
    masks = (np.zeros((b, 8), bool), np.zeros((b, 8), bool), np.zeros(b, bool))
    home = np.zeros(b)
    sense_tick(0, ranges, kinds, pose, radius, ip, centres, foraging, book[2], masks, home)
    steer_tick(0, pose, carrying, u, masks[1], home, fp, ip, foraging, command)
    from . import draws  # the robots' random draws, compiled

    draws.fill(np.zeros((b, 8), dtype=np.uint64), np.full(b, 6), 0, np.zeros((4, b, 6)))


def decision_buffers(b: int) -> tuple:
    """Fresh arrays (B, ...) for one tick's decisions: rows, stage, sensor_state, full_state,
    votes, distribution, action, robots_in_collision, previous_valid, C, P, reward."""
    i8 = np.int64
    return (
        np.empty(b, i8),
        np.empty(b, i8),
        np.empty((b, SENSORS), i8),
        np.empty(b, i8),
        np.empty((b, SENSORS), i8),
        np.empty((b, SENSORS)),
        np.empty(b, i8),
        np.empty(b, i8),
        np.empty(b, np.bool_),
        np.empty(b),
        np.empty(b),
        np.empty(b),
    )
