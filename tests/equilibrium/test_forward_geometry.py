"""forward_kinematics' geometry: the defaults reproduce the model before it, and each parameter does what it says.

The Geometry's platform_width (|AB|), base_clamp and platform_clamp (rigid lengths of each
panel at the rollers and at the platform, included in L_a and L_b), stiffness_ratio (EI_B / EI_A).
"""

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from flexpanel import PAPER_L_D, Geometry, forward_kinematics, load_table1
from flexpanel.equilibrium.geometry import GEOMETRY_PARAMETERS
from primary_reference import fine_continuation

L_D = PAPER_L_D
TABLE1 = load_table1()
TABLE1_L_A, TABLE1_L_B = TABLE1.L_a.to_numpy(float), TABLE1.L_b.to_numpy(float)

# (x_M, z_M, beta) of Table 1's 15 inputs by the model without geometry parameters, 21 nodes
# (provenance: docs/verification.md, "Reference values").
TABLE1_REFERENCE = np.array([
    [173.34954189369407, -125.72987702927058, 0.23803813898619056],
    [192.50042726569765, -151.64600255661207, 0.47546805885592913],
    [206.2463878467001, -181.50670484098393, 0.7104271848017601],
    [213.7754904837551, -213.35192781637988, 0.9382238244910052],
    [215.14517396805795, -244.3384796427341, 1.149440936137352],
    [222.87856221617346, -131.64888657176553, 0.23800379671651128],
    [240.63839323274658, -163.27053277390718, 0.47515335739478626],
    [252.1650347377565, -198.3707508156462, 0.7092459560908787],
    [256.86478084198274, -234.72405886791745, 0.9353247726782601],
    [272.4079860974639, -137.56503538682892, 0.23796088602251034],
    [288.7834202854454, -174.86994033675353, 0.4747680159528728],
    [298.1217268799147, -215.14420850667216, 0.707810636405839],
    [321.93790602588365, -143.4776953369578, 0.2379094466181273],
    [336.9370326300325, -186.43956439424483, 0.47431410860150747],
    [371.4684124223751, -149.38624188641037, 0.23784951748633262],
])
# (L_a, L_b, x_M, z_M, beta) on a wide grid (np.nan: the model did not converge), same provenance.
WIDE_REFERENCE = np.array([
    [60.0, 60.0, 60.0, -105.0, 0.0],
    [120.0, 60.0, 88.77786146157932, -117.76788987390711, 0.2856779165549645],
    [200.0, 60.0, 120.46119884432296, -146.58515751659695, 0.6648134865723634],
    [300.0, 60.0, 142.43542590026675, -193.09007437820296, 1.107759653923567],
    [450.0, 60.0, 145.45774337461563, -232.66003668240015, 1.4406504373453892],
    [600.0, 60.0, 145.63170885405907, -229.9945024130643, 1.4185764629771183],
    [800.0, 60.0, np.nan, np.nan, np.nan],
    [60.0, 120.0, 88.77786146157932, -92.23211012609289, -0.2856779165549645],
    [120.0, 120.0, 120.0, -105.0, 0.0],
    [200.0, 120.0, 156.14693510687212, -135.08839819357672, 0.3807193691904016],
    [300.0, 120.0, 184.9982655602741, -188.66307826699133, 0.8494254764633716],
    [450.0, 120.0, 187.68814151689335, -265.78831966133407, 1.4167165785878362],
    [600.0, 120.0, 178.97806893086656, -293.4643728601976, 1.6224190904086806],
    [800.0, 120.0, np.nan, np.nan, np.nan],
    [60.0, 200.0, 120.46119884432298, -63.41484248340307, -0.6648134865723634],
    [120.0, 200.0, 156.14693510687215, -74.91160180642332, -0.3807193691904015],
    [200.0, 200.0, 200.0, -105.0, 0.0],
    [300.0, 200.0, 240.63839323274658, -163.27053277390718, 0.47515335739478626],
    [450.0, 200.0, 255.15761712138703, -269.34253612641004, 1.1444079629379216],
    [600.0, 200.0, 232.98437362241293, -338.335592644195, 1.5723026699960365],
    [800.0, 200.0, 217.37059279703584, -363.0765678578643, 1.7416121545773362],
    [60.0, 300.0, 142.4354259002666, -16.909925621797345, -1.107759653923564],
    [120.0, 300.0, 184.99826556027412, -21.3369217330087, -0.8494254764633715],
    [200.0, 300.0, 240.63839323274658, -46.72946722609284, -0.4751533573947863],
    [300.0, 300.0, 300.0, -105.00000000000003, 0.0],
    [450.0, 300.0, 344.12405871804776, -231.8146123974256, 0.7061448531248955],
    [600.0, 300.0, 324.5123555465909, -352.8205034331046, 1.3043859111458505],
    [800.0, 300.0, 281.6418233273881, -424.01743821551145, 1.6950847253540275],
    [60.0, 450.0, 145.457743374616, 22.660036682396203, -1.4406504373453566],
    [120.0, 450.0, 187.68814151689307, 55.78831966133512, -1.4167165785878437],
    [200.0, 450.0, 255.15761712138706, 59.34253612640982, -1.1444079629379207],
    [300.0, 450.0, 344.12405871804776, 21.81461239742569, -0.7061448531248954],
    [450.0, 450.0, 450.0, -104.99999999999997, 0.0],
    [600.0, 450.0, 482.4636415202739, -281.09089922501647, 0.699919239216718],
    [800.0, 450.0, 423.77758261873896, -461.32666964192794, 1.3982973956254403],
    [60.0, 600.0, 145.63170885405896, 19.994502413066858, -1.4185764629771391],
    [120.0, 600.0, 178.978068930865, 83.46437286020128, -1.6224190904087088],
    [200.0, 600.0, 232.98437362241353, 128.3355926441938, -1.5723026699960287],
    [300.0, 600.0, 324.5123555465904, 142.82050343310573, -1.3043859111458567],
    [450.0, 600.0, 482.4636415202739, 71.09089922501644, -0.6999192392167178],
    [600.0, 600.0, 600.0, -105.00000000000006, 0.0],
    [800.0, 600.0, 607.1309295072278, -396.6025911833224, 0.895521130811459],
    [60.0, 800.0, np.nan, np.nan, np.nan],
    [120.0, 800.0, np.nan, np.nan, np.nan],
    [200.0, 800.0, 217.3705927970325, 153.07656785786855, -1.741612154577366],
    [300.0, 800.0, 281.64182332738847, 214.01743821551113, -1.6950847253540262],
    [450.0, 800.0, 423.777582618741, 251.32666964192504, -1.398297395625427],
    [600.0, 800.0, 607.1309295072276, 186.60259118332277, -0.8955211308114595],
    [800.0, 800.0, 800.0, -104.99999999999994, 0.0],
])


def pose_of(result):
    return np.stack([result.x_M, result.z_M, result.beta], axis=-1)


def assert_same_pose(a, b, mm=1e-9):
    """Poses equal to ``mm`` in position and to mm / L_d in angle (1e-9 mm is 5e-12 rad)."""
    a, b = np.asarray(a), np.asarray(b)
    np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
    np.testing.assert_allclose(a[..., :2], b[..., :2], rtol=0, atol=mm)
    np.testing.assert_allclose(a[..., 2], b[..., 2], rtol=0, atol=mm / L_D)


def test_defaults_reproduce_table1():
    assert TABLE1_REFERENCE.shape == (15, 3)
    r = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D)
    assert r.success.all()
    assert_same_pose(pose_of(r), TABLE1_REFERENCE)


def test_defaults_reproduce_a_wide_grid():
    """60-800 mm, both bending directions. The raw cold solve (branch="nearest") fails (nan) at
    (800, 60), (800, 120) and their mirrors, as the reference did; the default reaches them by
    continuation from the verified region, on the primary branch (against fine steps from equal lengths)."""
    nearest = forward_kinematics(WIDE_REFERENCE[:, 0], WIDE_REFERENCE[:, 1], L_d=L_D, branch="nearest")
    failed = np.isnan(WIDE_REFERENCE[:, 2])
    np.testing.assert_array_equal(nearest.converged, ~failed)
    r = forward_kinematics(WIDE_REFERENCE[:, 0], WIDE_REFERENCE[:, 1], L_d=L_D)
    assert r.success.all() and (r.continuation_steps[failed] > 0).all()
    assert_same_pose(pose_of(r)[~failed], WIDE_REFERENCE[~failed, 2:])
    assert_same_pose(pose_of(nearest)[~failed], WIDE_REFERENCE[~failed, 2:])
    reference = fine_continuation(WIDE_REFERENCE[failed, 0], WIDE_REFERENCE[failed, 1], L_d=L_D)
    assert_same_pose(pose_of(r)[failed], pose_of(reference), mm=1e-8)


def test_explicit_defaults_and_the_jacobian_option_change_nothing():
    L_a, L_b = np.meshgrid(np.linspace(100.0, 500.0, 9), np.linspace(100.0, 500.0, 9))
    plain = forward_kinematics(L_a, L_b, L_d=L_D)
    explicit = forward_kinematics(L_a, L_b, L_d=L_D, jacobian=True,
                                  geometry=Geometry(platform_width=L_D, base_clamp=0.0, platform_clamp=0.0,
                                                    stiffness_ratio=1.0))
    for name in ("x_M", "z_M", "beta", "force", "moment_A", "moment_B", "A", "B", "phi_nodes", "nit"):
        np.testing.assert_array_equal(getattr(explicit, name), getattr(plain, name), err_msg=name)
    assert plain.jacobian is None and plain.geometry_jacobian is None
    assert explicit.geometry_parameters == GEOMETRY_PARAMETERS == (
        "platform_width", "base_clamp", "platform_clamp", "stiffness_ratio")


@pytest.mark.parametrize("clamp", [5.0, 30.0])
def test_base_clamp_shifts_the_model_of_the_elastic_lengths(clamp):
    """A straight rigid length c at the rollers: the model with lengths L - c, moved by (c, 0)."""
    clamped = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, geometry=Geometry(base_clamp=clamp))
    shorter = forward_kinematics(TABLE1_L_A - clamp, TABLE1_L_B - clamp, L_d=L_D)
    assert clamped.success.all()
    assert_same_pose(pose_of(clamped), pose_of(shorter) + [clamp, 0.0, 0.0], mm=1e-10)
    np.testing.assert_allclose(clamped.force, shorter.force, rtol=1e-12, atol=0)


@pytest.mark.parametrize("clamp", [5.0, 30.0])
def test_platform_clamp_extends_the_elastic_ends_along_their_tangent(clamp):
    """A rigid length c at the platform, along the end tangent (angle -beta): the elastic
    model of L - c, its ends (and so M) moved by c (cos beta, -sin beta)."""
    clamped = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, geometry=Geometry(platform_clamp=clamp))
    shorter = forward_kinematics(TABLE1_L_A - clamp, TABLE1_L_B - clamp, L_d=L_D)
    beta = shorter.beta
    shift = clamp * np.stack([np.cos(beta), -np.sin(beta), 0 * beta], axis=-1)
    assert_same_pose(pose_of(clamped), pose_of(shorter) + shift, mm=1e-10)
    np.testing.assert_allclose(clamped.A, shorter.A + shift[:, :2], rtol=0, atol=1e-10)
    np.testing.assert_allclose(clamped.B, shorter.B + shift[:, :2], rtol=0, atol=1e-10)


def test_both_clamps_and_the_shapes():
    L_a, L_b, base, tip = np.array([300.0, 180.0]), np.array([200.0, 330.0]), 12.0, 20.0
    r = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(base_clamp=base, platform_clamp=tip), shapes=401)
    for shape, start_z, end, length in ((r.shape_A, 0.0, r.A, L_a), (r.shape_B, -L_D, r.B, L_b)):
        np.testing.assert_allclose(shape.s[:, -1], length)                    # the whole panel, clamps included
        np.testing.assert_allclose(shape.x[:, 0], 0.0, atol=1e-12)
        np.testing.assert_allclose(shape.z[:, 0], start_z, atol=1e-12)
        np.testing.assert_allclose(np.stack([shape.x[:, -1], shape.z[:, -1]], -1), end, atol=1e-9)
        polyline = np.hypot(np.diff(shape.x), np.diff(shape.z)).sum(axis=1)
        np.testing.assert_allclose(polyline, length, rtol=1e-5)
        on_base = shape.s <= base
        np.testing.assert_allclose(shape.phi[on_base], 0.0, atol=1e-12)        # straight along +X
        np.testing.assert_allclose(shape.x[on_base], shape.s[on_base], atol=1e-12)
        on_tip = shape.s >= (length - tip)[:, None]
        np.testing.assert_allclose(shape.phi[on_tip], np.broadcast_to(-r.beta[:, None], shape.phi.shape)[on_tip],
                                   atol=1e-12)                                 # straight along -beta
    AB = r.A - r.B
    np.testing.assert_allclose(np.hypot(AB[:, 0], AB[:, 1]), L_D, atol=1e-10)
    np.testing.assert_allclose(np.arctan2(AB[:, 0], AB[:, 1]), r.beta, atol=1e-13)


@pytest.mark.parametrize("width", [150.0, 190.0, 240.0])
def test_platform_width_closes_the_loop(width):
    r = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, geometry=Geometry(platform_width=width), shapes=True)
    assert r.success.all()
    AB = r.A - r.B
    np.testing.assert_allclose(np.hypot(AB[:, 0], AB[:, 1]), width, atol=1e-10)     # |AB| = w
    np.testing.assert_allclose(np.arctan2(AB[:, 0], AB[:, 1]), r.beta, atol=1e-13)  # Eq 10
    # The moment balance with the wider (or narrower) platform.
    cross = AB[:, 0] * r.force[:, 1] - AB[:, 1] * r.force[:, 0]
    np.testing.assert_allclose(r.moment_A + r.moment_B + cross, 0.0, atol=1e-14)
    np.testing.assert_allclose(r.shape_A.phi[:, -1], -r.beta, atol=1e-13)
    np.testing.assert_allclose(r.shape_B.phi[:, -1], -r.beta, atol=1e-13)
    # Equal lengths: symmetric S-bends, the platform stays upright at mid-height and comes
    # closer to the rollers (the panels are no longer straight).
    equal = forward_kinematics(300.0, 300.0, L_d=L_D, geometry=Geometry(platform_width=width))
    assert abs(equal.beta) < 1e-13 and abs(equal.z_M + L_D / 2) < 1e-10
    assert equal.x_M < 300.0 - 1e-3


def test_platform_width_equal_to_L_d_is_the_default():
    default = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D)
    same = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, geometry=Geometry(platform_width=L_D))
    np.testing.assert_array_equal(pose_of(same), pose_of(default))


@pytest.mark.parametrize("ratio", [0.5, 0.8, 1.6])
def test_stiffness_ratio_symmetry_under_swapping_the_panels(ratio):
    """Swapping the panels and inverting EI_B / EI_A mirrors the pose about z = -L_d/2."""
    geometry = dict(platform_width=200.0, base_clamp=4.0, platform_clamp=9.0)
    r = forward_kinematics(TABLE1_L_A, TABLE1_L_B, L_d=L_D, geometry=Geometry(stiffness_ratio=ratio, **geometry))
    swapped = forward_kinematics(TABLE1_L_B, TABLE1_L_A, L_d=L_D, geometry=Geometry(stiffness_ratio=1 / ratio,
                                                                                     **geometry))
    assert r.success.all() and swapped.success.all()
    np.testing.assert_allclose(swapped.x_M, r.x_M, rtol=0, atol=1e-10)
    np.testing.assert_allclose(swapped.z_M, -L_D - r.z_M, rtol=0, atol=1e-10)
    np.testing.assert_allclose(swapped.beta, -r.beta, rtol=0, atol=1e-12)
    # Per unit EI_A the force scales with the other panel's stiffness: p' = -p / kappa
    # (mirrored: x kept, z flipped).
    np.testing.assert_allclose(swapped.force * [-1.0, 1.0], r.force / ratio, rtol=1e-9, atol=1e-16)


def test_the_mirror_of_every_success_succeeds():
    """Over random geometries (seeded): the mirror image of a pose (lengths swapped, stiffness ratio inverted) is
    a success exactly when the pose is, and mirrors it. A stiff panel B makes the force large in units of EI_A:
    (153.414, 105.859) mm at kappa = 2.7641 was judged a runaway (status 2) while its mirror converged."""
    rng = np.random.default_rng(20261222)
    n = 400
    width = rng.uniform(0.3, 2.5, n) * L_D
    base = np.where(rng.random(n) < 0.5, rng.uniform(0.0, 20.0, n), 0.0)
    tip = np.where(rng.random(n) < 0.5, rng.uniform(0.0, 20.0, n), 0.0)
    ratio = np.exp(rng.uniform(np.log(0.2), np.log(5.0), n))
    L_a, L_b = rng.uniform(base + tip + 20.0, 600.0, (2, n))
    L_a[0], L_b[0], width[0], base[0], tip[0], ratio[0] = 153.414, 105.859, 106.325, 0.0, 8.574, 2.7641
    shared = dict(platform_width=width, base_clamp=base, platform_clamp=tip)
    r = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(stiffness_ratio=ratio, **shared))
    mirror = forward_kinematics(L_b, L_a, L_d=L_D, geometry=Geometry(stiffness_ratio=1 / ratio, **shared))
    np.testing.assert_array_equal(r.success, mirror.success)
    assert r.success[0] and r.success.mean() > 0.5
    ok = r.success
    np.testing.assert_allclose(mirror.x_M[ok], r.x_M[ok], rtol=0, atol=1e-7)
    np.testing.assert_allclose(mirror.z_M[ok], -L_D - r.z_M[ok], rtol=0, atol=1e-7)
    np.testing.assert_allclose(mirror.beta[ok], -r.beta[ok], rtol=0, atol=1e-9)


def test_stiffness_ratio_effects_are_sane():
    L_a, L_b = 300.0, 200.0
    base = forward_kinematics(L_a, L_b, L_d=L_D)
    poses = [forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(stiffness_ratio=ratio))
             for ratio in (0.25, 1.0, 4.0)]
    assert poses[1].x_M == base.x_M and poses[1].beta == base.beta
    for r, ratio in zip(poses, (0.25, 1.0, 4.0)):
        assert r.success
        AB = r.A - r.B
        # The platform's moments balance with panel B's moment weighted by its stiffness.
        assert abs(r.moment_A + ratio * r.moment_B + AB[0] * r.force[1] - AB[1] * r.force[0]) < 1e-14
    # A stiffer panel B (the shorter, inner one here) bends less: the tip turns less.
    assert poses[2].beta < poses[1].beta < poses[0].beta
    # Equal lengths: straight and unloaded whatever the stiffnesses.
    straight = forward_kinematics(250.0, 250.0, L_d=L_D, geometry=Geometry(stiffness_ratio=3.0))
    assert abs(straight.beta) < 1e-14 and abs(straight.x_M - 250.0) < 1e-12 and np.abs(straight.force).max() < 1e-18


def equilibrium_by_solve_bvp(L_a, L_b, L_d, width, base, tip, ratio):
    """The geometry options written independently as one BVP for scipy's solve_bvp (the
    elastic parts, panel B with its own stiffness), then the clamps added to the pose."""
    l_a, l_b = L_a - base - tip, L_b - base - tip

    def rhs(t, y, p):
        beta, p_x, p_z = p
        phi_a, k_a, _, _, phi_b, k_b, _, _ = y
        return np.vstack([
            l_a * k_a, l_a * (p_x * np.sin(phi_a) - p_z * np.cos(phi_a)), l_a * np.cos(phi_a), l_a * np.sin(phi_a),
            l_b * k_b, l_b * (-p_x * np.sin(phi_b) + p_z * np.cos(phi_b)) / ratio, l_b * np.cos(phi_b),
            l_b * np.sin(phi_b),
        ])

    def bc(ya, yb, p):
        beta, p_x, p_z = p
        return np.array([
            ya[0], ya[2], ya[3], ya[4], ya[6], ya[7] + L_d,
            yb[0] + beta, yb[4] + beta,
            yb[2] - yb[6] - width * np.sin(beta), yb[3] - yb[7] - width * np.cos(beta),
            yb[1] + ratio * yb[5] + width * (np.sin(beta) * p_z - np.cos(beta) * p_x),
        ])

    t = np.linspace(0, 1, 41)
    theta = (l_a - l_b) / L_d
    y = np.zeros((8, t.size))
    y[0], y[1], y[2] = -theta * t, -theta / l_a, l_a * t
    y[4], y[5], y[6], y[7] = -theta * t, -theta / l_b, l_b * t, -L_d
    sol = solve_bvp(rhs, bc, t, y, p=[theta, 0.0, 0.0], tol=1e-8, max_nodes=20000)
    assert sol.success, sol.message
    beta = sol.p[0]
    A, B = sol.y[2:4, -1], sol.y[6:8, -1]
    shift = np.array([base + tip * np.cos(beta), -tip * np.sin(beta)])
    M = (A + B) / 2 + shift
    return M[0], M[1], np.arctan2(A[0] - B[0], A[1] - B[1]), sol.p[1:]


@pytest.mark.parametrize("L_a, L_b, width, base, tip, ratio", [
    (250.0, 200.0, 180.0, 10.0, 15.0, 1.3),
    (180.0, 320.0, 235.0, 3.0, 20.0, 0.6),
    (400.0, 150.0, 210.0, 0.0, 25.0, 2.0),
])
def test_against_an_independent_bvp_solution(L_a, L_b, width, base, tip, ratio):
    r = forward_kinematics(L_a, L_b, L_d=L_D, geometry=Geometry(platform_width=width, base_clamp=base,
                                                                platform_clamp=tip, stiffness_ratio=ratio))
    x_M, z_M, beta, force = equilibrium_by_solve_bvp(L_a, L_b, L_D, width, base, tip, ratio)
    assert r.success
    assert abs(r.x_M - x_M) < 1e-7 and abs(r.z_M - z_M) < 1e-7
    assert abs(r.beta - beta) < 1e-9
    np.testing.assert_allclose(r.force, force, rtol=1e-7, atol=0)


def test_scale_invariance_with_the_geometry():
    """Scaling every length (clamps and platform width included) scales the pose."""
    geometry = dict(platform_width=190.0, base_clamp=10.0, platform_clamp=15.0)
    r = forward_kinematics(350.0, 250.0, L_d=210.0, geometry=Geometry(stiffness_ratio=1.4, **geometry))
    scaled = forward_kinematics(3.5, 2.5, L_d=2.1, geometry=Geometry(stiffness_ratio=1.4,
                                                                     **{k: v / 100 for k, v in geometry.items()}))
    np.testing.assert_allclose([scaled.x_M, scaled.z_M], [r.x_M / 100, r.z_M / 100], rtol=1e-12)
    assert abs(scaled.beta - r.beta) < 1e-13


def test_geometry_broadcasts_with_the_lengths():
    widths = np.array([190.0, 210.0, 230.0])
    ratios = np.array([[0.7], [1.5]])
    batch = forward_kinematics(300.0, 220.0, L_d=L_D, geometry=Geometry(platform_width=widths, stiffness_ratio=ratios,
                                                                        base_clamp=5.0))
    assert batch.x_M.shape == (2, 3)
    for i in range(2):
        for j in range(3):
            single = forward_kinematics(300.0, 220.0, L_d=L_D, geometry=Geometry(
                platform_width=widths[j], stiffness_ratio=float(ratios[i, 0]), base_clamp=5.0))
            assert abs(single.x_M - batch.x_M[i, j]) < 1e-11 and abs(single.beta - batch.beta[i, j]) < 1e-13


def test_warm_start_from_another_geometry():
    """A previous result for another geometry is a start (its predictor is not used)."""
    geometry = Geometry(platform_width=200.0, base_clamp=8.0, platform_clamp=12.0, stiffness_ratio=1.2)
    previous = forward_kinematics(300.0, 200.0, L_d=L_D, initial=forward_kinematics(299.0, 200.0, L_d=L_D))
    warm = forward_kinematics(301.0, 201.0, L_d=L_D, initial=previous, geometry=geometry)
    cold = forward_kinematics(301.0, 201.0, L_d=L_D, geometry=geometry)
    assert warm.success
    assert abs(warm.x_M - cold.x_M) < 1e-10 and abs(warm.beta - cold.beta) < 1e-13
    # Along a path in the same geometry the predictor applies (fewer iterations).
    first = forward_kinematics(300.0, 200.0, L_d=L_D, geometry=geometry)
    second = forward_kinematics(301.0, 200.5, L_d=L_D, initial=first, geometry=geometry)
    third = forward_kinematics(302.0, 201.0, L_d=L_D, initial=second, geometry=geometry)
    assert third.nit < second.nit
    assert abs(third.beta - forward_kinematics(302.0, 201.0, L_d=L_D, geometry=geometry).beta) < 1e-13


@pytest.mark.parametrize("name, bad, error, message", [
    ("platform_width", 0.0, ValueError, r"platform_width must be > 0 \(mm\)"),
    ("platform_width", -5.0, ValueError, r"platform_width must be > 0 \(mm\)"),
    ("platform_width", np.nan, ValueError, "platform_width must be finite"),
    ("platform_width", "wide", TypeError, "platform_width must be a real number"),
    ("base_clamp", -1.0, ValueError, r"base_clamp must be >= 0 \(mm\)"),
    ("base_clamp", np.inf, ValueError, "base_clamp must be finite"),
    ("platform_clamp", -0.5, ValueError, r"platform_clamp must be >= 0 \(mm\)"),
    ("platform_clamp", np.nan, ValueError, "platform_clamp must be finite"),
    ("stiffness_ratio", 0.0, ValueError, "stiffness_ratio must be > 0"),
    ("stiffness_ratio", -2.0, ValueError, "stiffness_ratio must be > 0"),
    ("stiffness_ratio", np.inf, ValueError, "stiffness_ratio must be finite"),
    ("stiffness_ratio", True, TypeError, "stiffness_ratio must be a real number"),
])
def test_bad_geometry_is_refused_by_name(name, bad, error, message):
    with pytest.raises(error, match=message):
        Geometry(**{name: bad})


def test_bad_geometry_in_an_array_is_named_with_its_index():
    with pytest.raises(ValueError, match=r"stiffness_ratio\[1\] = -1"):
        Geometry(stiffness_ratio=[1.0, -1.0])


def test_the_geometry_is_one_value_checked_against_L_d():
    with pytest.raises(TypeError, match="geometry must be a flexpanel.Geometry"):
        forward_kinematics(300.0, 200.0, L_d=L_D, geometry={"base_clamp": 5.0})
    with pytest.raises(TypeError, match="platform_widht"):
        Geometry(platform_widht=200.0)
    with pytest.raises(ValueError, match=r"platform_width / L_d = .* is outside \[0.001, 1000.0\]"):
        forward_kinematics(300.0, 200.0, L_d=L_D, geometry=Geometry(platform_width=1e7))
    with pytest.raises(ValueError, match=r"stiffness_ratio / 1 = .* is outside"):
        Geometry(stiffness_ratio=1e7)
    with pytest.raises(ValueError, match="do not broadcast together"):
        Geometry(platform_width=[200.0, 210.0], base_clamp=[1.0, 2.0, 3.0])
    geometry = Geometry(platform_width=[200.0, 210.0], base_clamp=5.0)
    assert geometry.shape == (2,) and not geometry.platform_width.flags.writeable
    assert geometry == Geometry(platform_width=np.array([200.0, 210.0]), base_clamp=5) and hash(geometry)
    assert Geometry().resolved(L_D) == Geometry(platform_width=L_D) != Geometry()
    assert Geometry(base_clamp=np.float64(3.0)).base_clamp == 3.0 and isinstance(Geometry(5.0).platform_width, float)


def test_lengths_that_leave_no_elastic_part_are_refused():
    with pytest.raises(ValueError, match=r"L_a must be longer than base_clamp \+ platform_clamp.*L_a = 20\.0"):
        forward_kinematics(20.0, 200.0, L_d=L_D, geometry=Geometry(base_clamp=10.0, platform_clamp=10.0))
    with pytest.raises(ValueError, match=r"L_b must be longer .*L_b = 25\.0"):
        forward_kinematics(300.0, [200.0, 25.0], L_d=L_D, geometry=Geometry(base_clamp=30.0))
    clamps = Geometry(base_clamp=10.0, platform_clamp=10.0)
    assert forward_kinematics(20.5, 200.0, L_d=L_D, geometry=clamps).status.dtype.kind == "i"
