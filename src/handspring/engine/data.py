"""Per-simulation state and scratch buffers (MuJoCo's ``mjData``).

Kernels write only here. Buffers are packed into few arrays with named rows
or columns (numba compile time grows with the number of array arguments).
Jacobian columns follow ``colmap``: the free coordinates during integration,
all coordinates for inverse dynamics.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from handspring.engine.jit import kernel, zero_arrays
from handspring.engine.model import Model

# rows of Data.gen (each of length nf; force rows are over the Jacobian columns)
(GEN_Q, GEN_QD, GEN_QDD, GEN_BIAS, GEN_QFRC_GRAVITY, GEN_QFRC_SPRING, GEN_QFRC_CONTACT,
 GEN_QFRC_FRICTION, GEN_QFRC_TOTAL, GEN_SOLVE, GEN_QFRC_ACTUATOR, GEN_QFRC_APPLIED) = range(12)
GEN_ROWS = 12
# columns of Data.frame
(FR_ANGLE, FR_COS, FR_SIN, FR_X, FR_Y, FR_OMEGA, FR_VX, FR_VY, FR_ALPHA, FR_AX, FR_AY,
 FR_FX, FR_FY, FR_MZ, FR_TWIST_W, FR_TWIST_VX, FR_TWIST_VY) = range(17)
FR_COLUMNS = 17
# columns of Data.contact
CT_GAP, CT_VN, CT_VT, CT_FN, CT_FT, CT_X, CT_Y, CT_TX, CT_TY, CT_S = range(10)
# columns of Data.friction
FRI_VT, FRI_FN_SUM, FRI_HOLD = range(3)
# columns of Data.crba: composite inertia about the world origin (mass, first moment x, y,
# moment of inertia)
CR_MASS, CR_HX, CR_HY, CR_INERTIA = range(4)
CR_COLUMNS = 4
# columns of Data.aba: articulated inertia about the world origin (symmetric 3×3 over
# (ω, v_x, v_y): entries 00, 01, 02, 11, 12, 22), articulated bias wrench (moment about the
# origin, force x, y), U = I·s, D = sᵀU, u = τ - sᵀp, and the acceleration from the free q̈
(AB_I00, AB_I01, AB_I02, AB_I11, AB_I12, AB_I22, AB_PZ, AB_PX, AB_PY, AB_UW, AB_UX, AB_UY,
 AB_D, AB_TAU, AB_AW, AB_AX, AB_AY) = range(17)
AB_COLUMNS = 17
MATS_MIN = 10  # Data.mats rows hold a fused subtree's 9 tabulated values and its mass (engine.fused)
# rows of Data.aux
AUX_VALUE, AUX_RATE, AUX_SOLVED_RATIO, AUX_SOLVED_SLOPE = range(4)
AUX_ROWS = 4
# columns of Data.actuator
ACTD_TORQUE, ACTD_EXTENSOR, ACTD_FLEXOR, ACTD_OMEGA_EXTENSOR, ACTD_OMEGA_FLEXOR = range(5)


class Data(NamedTuple):
    gen: np.ndarray  # (12, nf) generalised quantities: q, q̇, q̈ (SI, rad), bias, forces per source,
    #                  total force (applied + gravity - bias), solve scratch, actuator forces,
    #                  applied force (springs, contacts, friction, actuators); after the forward
    #                  pass the point forces are in the frames' wrenches only, not in these rows
    #                  (forward.projected_forces adds them)
    colmap: np.ndarray  # (nf,) int, Jacobian column of each coordinate or -1
    lock: np.ndarray  # (nf,) int, friction element whose stiction locks the frame's coordinate, or -1
    crba: np.ndarray  # (nf, 4) scratch of the composite-rigid-body mass matrix (CR_* columns)
    aba: np.ndarray  # (nf, 17) scratch of the articulated-body solve (AB_* columns)
    frame: np.ndarray  # (nf, 17) world angle (rad), cos, sin, origin x, y (m), ω (rad/s),
    #                    origin velocity x, y (m/s), α and origin acceleration x, y from the
    #                    accelerations without a column plus velocity products, the
    #                    external point forces on the frame: force x, y (N), moment about its
    #                    origin (N·m), and the unit twist of the frame's own coordinate about
    #                    the world origin (ω; velocity x, y of the body point at the origin),
    #                    set where the coordinate has a column
    mats: np.ndarray  # (1, m, m), m = max(nf, 10): [0] mass matrix over the columns
    #                  (forward.mass_matrix_and_forcing); during the integration of a model with
    #                  fused subtrees, row z holds subtree z's tabulated values (engine.fused)
    contact: np.ndarray  # (nc, 10) gap d (m, <0 penetration), v_n, v_t (m/s, relative to the
    #                      surface), R_n, R_t (N, on the point), point x, y, world tangent x, y,
    #                      tangential position s = (P - O)·t along the surface (m)
    friction: np.ndarray  # (nr, 3) reference v_t (m/s), ΣR_n (N), holding force F_s (N)
    aux: np.ndarray  # (4, n_aux) auxiliary states and their rates; for a series elastic generator's
    #                  contractile angle also the torque ratio F̃ its last velocity solve found and
    #                  dF̃/dω there (0: none yet), which seed the next solve
    actuator: np.ndarray  # (na, 5) net joint torque (N·m, positive extending, multiplier applied),
    #                       extensor and flexor torques (N·m, one generator, >= 0), extensor and
    #                       flexor contractile shortening velocities (°/s; series elastic only)
    status: np.ndarray  # (2,) int: [code, detail index]


def make_data(model: Model) -> Data:
    """Allocate zeroed buffers sized for ``model`` (the state :func:`reset_data` restores)."""
    nf, nc, nr = model.n_frame, model.n_contact, model.n_friction
    frame = np.zeros((nf, FR_COLUMNS))
    frame[:, FR_COS] = 1.0
    return Data(
        gen=np.zeros((GEN_ROWS, nf)), colmap=np.full(nf, -1, np.int64),
        lock=np.full(nf, -1, np.int64), crba=np.zeros((nf, CR_COLUMNS)),
        aba=np.zeros((nf, AB_COLUMNS)), frame=frame,
        mats=np.zeros((1, max(nf, MATS_MIN), max(nf, MATS_MIN))),
        contact=np.zeros((nc, 10)), friction=np.zeros((nr, 3)), aux=np.zeros((AUX_ROWS, model.n_aux)),
        actuator=np.zeros((model.n_actuator, 5)), status=np.zeros(2, np.int64),
    )


def reset_data(data: Data) -> None:
    """Return ``data`` to the state :func:`make_data` allocates (for buffers reused from run
    to run: nothing of a previous run, such as the contractile-velocity seeds, may leak).
    :func:`reset_data_compiled` does the same inside a kernel."""
    for array in data:
        array.fill(0)
    data.frame[:, FR_COS] = 1.0


@kernel
def reset_data_compiled(data):
    """:func:`reset_data` for a kernel (the batch of a match resets between its simulations)."""
    zero_arrays(data)
    for k in range(data.frame.shape[0]):
        data.frame[k, FR_COS] = 1.0
