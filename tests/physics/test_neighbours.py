"""Neighbour search against brute force (sec. 2.4)."""

import numpy as np
from sph_cases import make_state

from radsph.physics.backend import CpuBackend


def _random_state(n=600, n_reserve=20, seed=7):
    rng = np.random.default_rng(seed)
    x = rng.uniform(0, 1, (n, 3))
    h = rng.uniform(0.04, 0.12, n)
    st = make_state(x, np.r_[h, np.full(n_reserve, 0.08)], n_reserve=n_reserve)
    # a few inactive rows in the middle of the cloud: never neighbours
    st.active[rng.choice(n, 15, replace=False)] = 0
    return st


def _brute(st, alpha):
    act = np.flatnonzero(st.active == 1)
    d = np.linalg.norm(st.x[:, None, :] - st.x[None, :, :], axis=2)
    s = st.h[:, None] + st.h[None, :]
    cand, true = {}, {}
    for i in act:
        ok = (st.active == 1) & (np.arange(st.n) != i)
        cand[i] = np.flatnonzero(ok & (d[i] ** 2 <= (1 + alpha) * s[i] ** 2))
        true[i] = np.flatnonzero(ok & (d[i] < s[i]))
    return cand, true


def test_candidates_and_true_neighbours_equal_brute_force():
    st = _random_state()
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 10_000}, None)
    assert be.need_resort(st)
    perm = be.resort(st)
    assert sorted(perm.tolist()) == list(range(st.n))
    # active rows come first, in cell order
    n_act = int(st.active.sum())
    assert np.all(st.active[:n_act] == 1) and np.all(st.active[n_act:] == 0)
    be.classify(st)
    cand, true = _brute(st, 0.25)
    _check_lists(st, cand, true)
    assert not be.need_resort(st)


def _check_lists(st, cand, true):
    """Row i's candidates are its true neighbours (ascending, the prefix the pair loops
    read) followed by the other candidates (ascending)."""
    nb = st.neighbours
    for i in range(st.n):
        c = nb.cand[nb.cand_start[i]:nb.cand_start[i + 1]]
        t = nb.nbr[nb.nbr_start[i]:nb.nbr_end[i]]
        if st.active[i] != 1:
            assert t.size == 0
            continue
        assert np.array_equal(np.sort(c), cand[i])
        assert np.array_equal(t, true[i])
        assert np.array_equal(c[:t.size], t)
        assert np.all(np.diff(c[t.size:]) > 0)


def test_true_neighbours_follow_the_particles_between_resorts():
    """Particles move between re-sorts: each classification rebuilds the true prefix from
    the candidates split by the previous one, and it equals the brute-force list."""
    st = _random_state()
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 10_000}, None)
    be.resort(st)
    cand, _ = _brute(st, 0.25)
    rng = np.random.default_rng(5)
    act = st.active == 1
    changed, before = 0, None
    for _ in range(4):
        be.classify(st)
        d = np.linalg.norm(st.x[:, None, :] - st.x[None, :, :], axis=2)
        s = st.h[:, None] + st.h[None, :]
        true = {i: cand[i][d[i, cand[i]] < s[i, cand[i]]] for i in cand}
        _check_lists(st, cand, true)
        if before is not None:
            changed += sum(not np.array_equal(true[i], before[i]) for i in cand)
        before = true
        st.x[act] += rng.normal(scale=0.05 * st.h[act, None], size=(int(act.sum()), 3))
    assert changed > len(cand)    # the true lists did change from one cycle to the next


def test_reserve_permutation_and_stack_remap():
    from radsph.state import Reserve
    st = _random_state(n=200, n_reserve=5)
    st.reserve = Reserve(stack=np.array([[200, 201, 202, 203, 204]]), count=np.array([5]))
    ids = st.node_id[200:205].copy()
    be = CpuBackend(st, None, None)
    be.resort(st)
    assert np.array_equal(st.node_id[st.reserve.stack[0]], ids)


def test_nneigh_keeps_the_nearest_and_lneigh_reduces_h():
    st = _random_state(n=400, n_reserve=0, seed=2)
    st.active[:] = 1
    st.h[:] = 0.15
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 30}, None)
    be.resort(st)
    nb = st.neighbours
    d = np.linalg.norm(st.x[:, None] - st.x[None], axis=2)
    for i in range(0, st.n, 7):
        c = nb.cand[nb.cand_start[i]:nb.cand_start[i + 1]]
        assert c.size <= 30 and np.all(np.diff(c) > 0)
        others = np.delete(np.arange(st.n), i)
        ratio = d[i, others] / (st.h[i] + st.h[others])
        ok = ratio <= np.sqrt(1.25)
        if ok.sum() > 30:
            kth = np.sort(ratio[ok])[29]
            assert np.all(d[i, c] / (st.h[i] + st.h[c]) <= kth + 1e-15)
    st2 = _random_state(n=400, n_reserve=0, seed=2)
    st2.active[:] = 1
    st2.h[:] = 0.15
    be2 = CpuBackend(st2, {"Alpha_sort": 0.25, "Lneigh": 25, "Nneigh": 1000}, None)
    be2.resort(st2)
    h_before = st2.h.copy()
    be2.classify(st2)
    assert np.all(st2.h <= h_before) and np.any(st2.h < h_before)
    counts = st2.neighbours.nbr_end - st2.neighbours.nbr_start[:-1]
    assert counts.max() < 60


def test_nneigh_cap_next_to_walls_keeps_the_ghosts_of_the_kept_rows():
    """Rows beyond Nneigh real candidates next to planes: each row's list is its Nneigh
    nearest real candidates (ascending) followed by the ghosts, within the search
    radius, of those rows and of itself, and nothing else (the list is one compact CSR:
    the rows capped keep fewer ghosts than their full neighbourhood has)."""
    from radsph.physics.ghosts import SymmetryPlanes

    rng = np.random.default_rng(3)
    x = rng.uniform(0.0, 1.0, (500, 3)) * [1.0, 1.0, 0.5]
    planes = SymmetryPlanes(origin=[[0, 0, 0], [0, 0, 0]], normal=[[0, 0, 1], [1, 0, 0]],
                            tied=[False, False], ilev=[1, 1])
    st = make_state(x, np.full(x.shape[0], 0.12))
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 30}, planes)
    be.resort(st)
    nb, g, n = st.neighbours, st.ghosts, st.n
    assert nb.cand_start[-1] == nb.cand.size and g.n > 0
    capped_near_wall = 0
    for i in range(n):
        c = nb.cand[nb.cand_start[i]:nb.cand_start[i + 1]]
        real, ghosts = c[c < n], c[c >= n]
        assert real.size <= 30 and np.all(np.diff(real) > 0)
        assert np.array_equal(c[:real.size], real)
        keep = np.r_[real, i]
        d = np.linalg.norm(g.x - st.x[i], axis=1)
        within = d ** 2 <= 1.25 * (st.h[i] + st.h[g.owner]) ** 2
        want = np.flatnonzero(within & np.isin(g.owner, keep)) + n
        assert set(ghosts.tolist()) == set(want.tolist()), f"row {i}"
        full = np.linalg.norm(st.x - st.x[i], axis=1) ** 2 <= 1.25 * (st.h[i] + st.h) ** 2
        if full.sum() - 1 > 30 and np.count_nonzero(within) > want.size:
            capped_near_wall += 1
    assert capped_near_wall > 0     # some rows did drop ghosts with the cap


def test_resort_criterion_triggers_on_displacement():
    st = _random_state(n=300, n_reserve=0)
    be = CpuBackend(st, None, None)
    be.resort(st)
    be.classify(st)
    assert not be.need_resort(st)
    act = st.active == 1
    st.x[act] += 1e-4           # uniform translation: no relative motion
    assert not be.need_resort(st)
    st.x[np.flatnonzero(act)[0]] += 0.05   # one particle moves much
    assert be.need_resort(st)
    be.resort(st)
    st.active[np.flatnonzero(st.active == 0)[0]] = 1   # a particle becomes active
    assert be.need_resort(st)


def test_ghost_box_pruning_keeps_every_ghost_candidate(monkeypatch):
    """Skipping the images whose ghost box is out of reach gives the same candidate lists
    as looking at every image, for a box tank of five planes (edge and corner images)."""
    from radsph.physics import neighbours as nb
    from radsph.physics.ghosts import SymmetryPlanes

    rng = np.random.default_rng(3)
    dx = 0.1
    x = rng.uniform(0.0, 1.0, (1500, 3)) * [1.0, 0.6, 0.8]
    planes = SymmetryPlanes(origin=[[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0.6, 0], [0, 0, 0]],
                            normal=[[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]],
                            tied=[False] * 5, ilev=[1] * 5)
    lists = []
    for prune in (True, False):
        if not prune:
            def everything(ghost_of, gx, n):
                box = np.empty((ghost_of.shape[0], 2, 3))
                box[:, 0], box[:, 1] = -np.inf, np.inf
                return box
            monkeypatch.setattr(nb, "ghost_boxes", everything)
        s = make_state(x, np.full(x.shape[0], 1.2 * dx), dx=dx)
        be = CpuBackend(s, None, planes)
        be.resort(s)
        lists.append((s.neighbours.cand_start.copy(), s.neighbours.cand.copy()))
    assert np.array_equal(lists[0][0], lists[1][0])
    assert np.array_equal(lists[0][1], lists[1][1])
    assert lists[0][1].max() >= x.shape[0]   # ghost candidates are present


def _brute_true_pairs(st, be):
    """Every (i, j) closer than h_i + h_j, j a real row or a mirror image of any active
    row across the tank's images (extended index of that ghost, or -1 when the re-sort
    did not make it)."""
    act = np.flatnonzero(st.active == 1)
    im, g = be.images, st.ghosts
    ghost_index = {(int(m), int(o)): st.n + q for q, (o, m) in enumerate(zip(g.owner, g.plane,
                                                                         strict=True))}
    pairs = {}
    for i in act:
        d = np.linalg.norm(st.x[act] - st.x[i], axis=1)
        js = act[(d < st.h[i] + st.h[act]) & (act != i)]
        found = set(js.tolist())
        for m in range(im.n):
            gx = st.x[act] @ im.A[m].T + im.b[m]
            dg = np.linalg.norm(gx - st.x[i], axis=1)
            for o in act[dg < st.h[i] + st.h[act]]:
                found.add(ghost_index.get((m, int(o)), -1))
        pairs[i] = found
    return pairs


def test_resort_criterion_keeps_every_true_neighbour_with_walls():
    """A sheared flow that runs into the walls of a tank: after every cycle's test (and
    the re-sort it asks for) the true lists hold every pair within the support, real and
    mirrored, as brute force finds them.  The spread of the real displacements alone
    (MAJORD) never asks for a re-sort here: the particles close on their ghosts."""
    from radsph.physics.ghosts import SymmetryPlanes

    rng = np.random.default_rng(11)
    x = rng.uniform(0.05, 0.95, (700, 3)) * [1.0, 0.5, 0.6]
    planes = SymmetryPlanes(origin=[[0, 0, 0], [1, 0, 0], [0, 0, 0], [0, 0.5, 0], [0, 0, 0]],
                            normal=[[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]],
                            tied=[False, True, False, False, False], ilev=[1] * 5)
    st = make_state(x, rng.uniform(0.05, 0.07, x.shape[0]))
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 10_000}, planes)
    be.resort(st)
    resorts, spread_resorts = 0, 0
    for step in range(50):
        act = st.active == 1
        xa = st.x[act]
        # shear along x growing with z, a drift towards the floor and the x = 1 wall
        st.x[act] += np.column_stack([0.004 * xa[:, 2] / 0.6 + 0.002,
                                      0.0005 * np.sin(7.0 * xa[:, 0]),
                                      -0.0015 * np.ones(xa.shape[0])])
        st.h[act] *= 1.0 + 0.001 * rng.uniform(-1, 1, int(act.sum()))
        disp = st.x[act] - st.x_sort[act]
        majord = 0.5 * np.linalg.norm(disp.max(axis=0) - disp.min(axis=0))
        spread_resorts += bool(np.any(np.sqrt(1.25) * st.h_sort[act] - majord <= st.h[act]))
        if be.need_resort(st):
            be.resort(st)
            resorts += 1
        else:
            be.update_ghosts(st)
        be.classify(st)
        if step % 10 == 9:
            nb = st.neighbours
            for i, want in _brute_true_pairs(st, be).items():
                assert -1 not in want, f"step {step}: row {i} lacks a ghost"
                got = set(nb.nbr[nb.nbr_start[i]:nb.nbr_end[i]].tolist())
                assert got == want, f"step {step}: row {i}"
    assert st.x[:, 2].min() < 0.01 and resorts > 0      # the flow did reach the floor
    assert spread_resorts == 0


def test_neighbourhood_test_resorts_less_than_the_global_spread():
    """A shear layer (velocity rising with z over a long box, no walls): the true lists
    stay complete, and testing each particle against the spread of its own
    neighbourhood re-sorts less often than the spread of all displacements would."""
    rng = np.random.default_rng(4)
    x = rng.uniform(0.0, 1.0, (900, 3)) * [0.3, 0.3, 1.5]
    st = make_state(x, np.full(x.shape[0], 0.06))
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 10_000}, None)
    be.resort(st)
    cand, _ = _brute(st, 0.25)
    resorts, spread_resorts = 0, 0
    for step in range(40):
        st.x[:, 0] += 0.002 * st.x[:, 2]
        disp = st.x - st.x_sort
        majord = 0.5 * np.linalg.norm(disp.max(axis=0) - disp.min(axis=0))
        spread_resorts += bool(np.any(np.sqrt(1.25) * st.h_sort - majord <= st.h))
        if be.need_resort(st):
            be.resort(st)
            resorts += 1
        be.classify(st)
        if step % 8 == 7:
            _, true = _brute(st, 0.25)
            nb = st.neighbours
            for i in range(st.n):
                assert np.array_equal(nb.nbr[nb.nbr_start[i]:nb.nbr_end[i]], true[i])
    assert 0 < resorts < spread_resorts / 2


def test_resort_test_survives_a_nan_position():
    """A blown-up particle (NaN position) must not crash the test: the cycle's finite
    check is the one that stops the run, with its message."""
    st = _random_state(n=300, n_reserve=0)
    be = CpuBackend(st, None, None)
    be.resort(st)
    st.x[:, 0] += 0.3 * st.x[:, 2]          # enough shear for the voxel test
    st.x[5] = np.nan
    assert be.need_resort(st) in (True, False)


def test_resort_test_is_safe_for_random_smooth_flows():
    """Random smooth velocity fields (sums of sine modes) with growing and shrinking h,
    in a tank with two walls: whenever the test lets the lists stand, classification
    finds every pair within the support that brute force finds (real and mirrored)."""
    from radsph.physics.ghosts import SymmetryPlanes

    rng = np.random.default_rng(21)
    x = rng.uniform(0.02, 0.98, (350, 3)) * [1.0, 0.6, 0.6]
    planes = SymmetryPlanes(origin=[[0, 0, 0], [0, 0, 0]], normal=[[1, 0, 0], [0, 0, 1]],
                            tied=[False, False], ilev=[1, 1])
    st = make_state(x, rng.uniform(0.06, 0.08, x.shape[0]))
    be = CpuBackend(st, {"Alpha_sort": 0.25, "Lneigh": 10_000, "Nneigh": 10_000}, planes)
    be.resort(st)
    kept = 0
    for step in range(30):
        k = rng.normal(size=(3, 3)) * 6.0
        amp = rng.normal(size=(3, 3)) * 0.0008
        ph = rng.uniform(0, 2 * np.pi, (3, 3))
        act = st.active == 1
        xa = st.x[act]
        st.x[act] += sum(np.sin(xa @ k[m] + ph[m][0])[:, None] * amp[m] for m in range(3))
        st.x[act] += [0.0, 0.0, -0.0006]
        st.h[act] *= 1.0 + 0.002 * rng.uniform(-1, 1, int(act.sum()))
        if be.need_resort(st):
            be.resort(st)
        else:
            be.update_ghosts(st)
            kept += 1
        be.classify(st)
        nb = st.neighbours
        for i, want in _brute_true_pairs(st, be).items():
            assert -1 not in want, f"step {step}: row {i} lacks a ghost"
            assert set(nb.nbr[nb.nbr_start[i]:nb.nbr_end[i]].tolist()) == want, \
                f"step {step}: row {i}"
    assert kept > 5   # the lists were kept on several cycles, so the test was exercised


def test_resort_releases_the_pair_records_before_building_new_lists():
    """The re-sort gives the pair loops' scratch records back before it builds the new
    candidate lists, so that its temporaries and the records are never resident together
    (the peak memory of a run: bench/RESULTS.md).  The reference the /SPH/SHIFT step keeps
    to the force records must go with them: with it, a 100k channel peaked at 1,080 instead
    of 890 B per particle."""
    import gc
    import weakref

    from sph_cases import backend_pass, lattice

    dx = 0.1
    x = lattice(6, 6, 6, dx)
    st = make_state(x, 1.3 * dx, dx=dx, qa=0.1, qb=0.1)
    be = CpuBackend(st, None, None)
    backend_pass(st, be, 1e-4)
    assert be._force_records is not None       # the forces took the record path
    records = weakref.ref(be._records)
    be.resort(st)
    gc.collect()
    assert records() is None
