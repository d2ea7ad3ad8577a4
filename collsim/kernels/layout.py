"""Named slots of every packed array, shared by ``collsim.pack`` and the kernels.

Packed inputs of a batch (built by ``collsim.pack``, read by ``simulate_batch``)::

    ship_table  float64[n_ships, N_SHIP]   one row per *distinct* ship (dimensions, mass matrix,
                                           its inverse, hydrostatics, drag, bow, and where its
                                           oscillators, memory tables and blocks and girder are)
    case_table  float64[n_cases, N_CASE]   one row per case (collision, side, environment, solver)
    ship_a      int64[n_cases]             row of ship_table for the striking ship A
    ship_b      int64[n_cases]             row of ship_table for the struck ship B
    osc_table   float64[n_osc, N_OSC]      sloshing oscillators of all distinct ships; a ship's rows
                                           are SH_OSC_START .. + SH_OSC_COUNT
    mem_table   float64[n_rows, n_k]       retardation functions K_ij(k·Δt) (radiation = "memory"):
                                           N_MEM_PAIRS rows per ship from SH_MEM_START, SH_MEM_N used

Outputs::

    out         float64[n_cases, N_OUT]    energies and damage measures (OUT_* slots)
    status      int64[n_cases]             STATUS_* code
    path        float64[n_cases, PATH_N, 2] bulb-tip path in B's frame (x from midship, depth)
    ts          float64[n_rows, N_TS]      time series of one case (single runs only)

State vector of one case (integrated by DP5)::

    [ A: x y z φ θ ψ u v w p q r | B: same | W_* | p ṗ | ξ ξ̇ per oscillator (A's, then B's) | memory ]
      ST_A + S_*                   ST_B + S_*  24 ..     N_STATE ..                               states

Per-case work arrays of the kernel (``collsim.kernels.case``): the contact scratch (CS_*, written by
each contact evaluation), the rotation scratch (R_*), the right-hand side's scratch (WK_*) and the run
tracker (TR_*).

Every index below is a module constant (Numba freezes module globals at compile time).
"""


class _Slots:
    def __init__(self):
        self.n = 0

    def take(self, k: int = 1) -> int:
        i = self.n
        self.n += k
        return i


# ---------------------------------------------------------------- ship table
_s = _Slots()
SH_L = _s.take()            # waterline length [m]
SH_B = _s.take()            # breadth [m]
SH_D = _s.take()            # depth [m]
SH_T = _s.take()            # draught [m]
SH_KG = _s.take()           # COG above keel [m]
SH_LCG = _s.take()          # COG forward of midship [m]
SH_MASS = _s.take()         # displacement mass [kg]
SH_M = _s.take(36)          # generalised mass M = M_RB + A (6×6, row-major)
SH_MINV = _s.take(36)       # M⁻¹
SH_C33 = _s.take()          # heave restoring ρgA_w [N/m]
SH_C35 = _s.take()          # heave–pitch coupling ρgA_w·x_f [N]
SH_C44 = _s.take()          # roll restoring ρg∇GM_T [N m]
SH_C55 = _s.take()          # pitch restoring ρg∇GM_L [N m]
SH_WETTED = _s.take()       # wetted surface [m2]
SH_CD = _s.take()           # sectional cross-flow drag coefficient
SH_X_AFT = _s.take()        # aft end of the waterline, body x [m]
SH_X_FWD = _s.take()        # fore end of the waterline, body x [m]
SH_BOW_A = _s.take()        # paraboloid a [m]
SH_BOW_B = _s.take()        # paraboloid b [m]
SH_BOW_C = _s.take()        # paraboloid c [m]
SH_BOW_LEN = _s.take()      # usable axial length [m]
SH_TIP_X = _s.take()        # tip, body x [m]
SH_TIP_Z = _s.take()        # tip, body z [m] (table shapes: the reference point of the path)
SH_BOW_SHAPE = _s.take()    # BOW_PARABOLOID or BOW_TABLE
SH_BOW_TAB = _s.take()      # table shapes: offset of the bow's block in the bow table (BT_*)
SH_OSC_START = _s.take()    # first row of this ship's sloshing oscillators in the oscillator table
SH_OSC_COUNT = _s.take()    # number of oscillators (tanks × 2 directions × modes; 0: liquid rigid)
SH_BEAM_ON = _s.take()      # 1.0: first horizontal bending mode of the hull girder modelled
SH_BEAM_OMEGA = _s.take()   # ω1 [rad/s]
SH_BEAM_ZETA = _s.take()    # damping ratio
SH_BEAM_MSTAR = _s.take()   # modal mass μL [kg]
SH_BEAM_X0 = _s.take()      # beam coordinate (from the aft end) of the COG [m]
SH_BEAM_L = _s.take()       # beam length [m]
SH_MEM_START = _s.take()    # first row of this ship's retardation tables in the memory table
SH_MEM_N = _s.take()        # samples per table (K at k·Δt, k = 0 … N−1); 0: no convolution
SH_SS_START = _s.take()     # first row of this ship's state-space memory blocks in the block table
SH_SS_COUNT = _s.take()     # number of blocks (0: no state-space memory)
SH_SS_STATES = _s.take()    # number of states of those blocks
N_SHIP = _s.n
#: DOF pairs (0-based) of the retardation tables, in table order; couplings are symmetric
MEM_PAIRS = ((1, 1), (2, 2), (3, 3), (4, 4), (5, 5), (1, 3), (1, 5), (3, 5), (2, 4))
N_MEM_PAIRS = len(MEM_PAIRS)

# ---------------------------------------------------------------- sloshing oscillator table
# one row per oscillating mass (Graham & Rodriguez): tank × direction × mode, grouped by ship
_s = _Slots()
OS_DIR = _s.take()          # 0: surge (body x), 1: sway (body y)
OS_X = _s.take()            # tank centre, body frame [m]
OS_Y = _s.take()
OS_Z = _s.take()
OS_MASS = _s.take()         # m_n [kg]
OS_OMEGA = _s.take()        # ω_n [rad/s]
OS_ZETA = _s.take()         # damping ratio ζ_n
OS_WALL = _s.take()         # wall elevation per unit displacement of the mass
OS_FREEBOARD = _s.take()    # tank height − water depth [m]
OS_GROUP = _s.take()        # tank·2 + direction: the modes whose wall elevations add up
N_OSC = _s.n

# ---------------------------------------------------------------- side models
#: most layers a layered side may have (they travel in the case row)
MAX_LAYERS = 16
#: member types a layer's crushing energy is reported under (energy table: member_energy_<type>)
MEMBER_TYPES = ("outer_shell", "web_frames", "stringers", "inner_hull", "other")
N_MEMBERS = len(MEMBER_TYPES)

# ---------------------------------------------------------------- case table
_s = _Slots()
CP_SPEED = _s.take()        # A's initial surge speed [m/s]
CP_ANGLE = _s.take()        # collision angle β [rad]
CP_X_CONTACT = _s.take()    # contact point on B, body x [m] (= e·L_B − lcg_B)
CP_STRUCK_SPEED = _s.take() # B's initial surge speed [m/s]
CP_DT = _s.take()           # time step [s]
CP_N_STEPS = _s.take()      # maximum number of steps (max_duration / dt)
CP_RHO = _s.take()          # water density [kg/m3]
CP_NU = _s.take()           # kinematic viscosity [m2/s]
CP_G = _s.take()            # gravity [m/s2]
CP_SIGMA = _s.take()        # crushing strength σ_c [Pa]
CP_MU = _s.take()           # friction coefficient
CP_SPRINGBACK = _s.take()   # elastic recovery distance [m]
CP_DRAG = _s.take()         # 1.0: drag and surge friction on
CP_RESTORING = _s.take()    # 1.0: hydrostatic restoring on
CP_STAGE_CONTACT = _s.take()  # 1.0: contact re-evaluated at every DP5 stage
CP_MIDPOINT_CONTACT = _s.take()  # 1.0: contact and drag evaluated at the predicted mid-step state, held
CP_OUTPUT_INTERVAL = _s.take()  # time-series sampling, in steps
CP_N_ELEMENTS = _s.take()   # contact elements across the expected patch (the cells: CP_GRID_DU/DW, pack)
CP_SLIDE = _s.take()        # sliding allowance of the crush grid [m]
CP_ROLL_LIMIT = _s.take()   # roll limit [rad]
CP_END_DWELL = _s.take()    # the time out of contact that ends the run after a separation [s] (0: the first)
CP_COLUMN_SKIP = _s.take()  # 1.0: the paraboloid's column loop passes over columns bounded to carry nothing (contact.py)
CP_FC_X = _s.take()         # table bows: the front point that touches the side first, A body x, y [m]
CP_FC_Y = _s.take()
CP_GLANCING = _s.take()     # table bows: 1.0 when that point is beyond the described bow
CP_GRID_DU = _s.take()      # table bows: crush-grid cell sizes [m] (0: the paraboloid's own sizing)
CP_GRID_DW = _s.take()
CP_GRID_HU = _s.take()      # table bows: crush-grid half extents along e1 and e2 [m]
CP_GRID_HW = _s.take()
CP_GRID_ZA = _s.take()      # table bows: A body z of the grid's centre line [m]
CP_LAYERS = _s.take()       # layers of a layered side (0: homogeneous, crushing strength CP_SIGMA)
CP_LAYER_END = _s.take(MAX_LAYERS)     # layer k fills the depths CP_LAYER_END[k − 1] (0 for k = 0) … [k] [m]
CP_LAYER_P = _s.take(MAX_LAYERS)       # its crushing pressure [Pa]
CP_LAYER_MEMBER = _s.take(MAX_LAYERS)  # its member type (index into MEMBER_TYPES)
CP_LAYER_RESIDUAL = _s.take(MAX_LAYERS)  # its pressure once its plating has ruptured [Pa] (= CP_LAYER_P if none)
CP_LAYER_PLATING = _s.take(MAX_LAYERS)  # the plating it belongs to: 0 the outer shell, 1 the inner hull, −1 none
CP_WEB_Q = _s.take()        # double hull: web frames' crushing force per unit length of their cut [N/m] (0: none)
CP_WEB_X = _s.take()        #  x from midship of one web frame, their spacing [m]
CP_WEB_S = _s.take()
CP_STR_Q = _s.take()        #  stringers' crushing force per unit length [N/m], one's height above keel, spacing [m]
CP_STR_Z = _s.take()
CP_STR_S = _s.take()
CP_MEMBER_W = _s.take()     #  the depth range 0 … w the members fill (the double side's width) [m]
CP_BREACH_OUTER = _s.take() # depth at which the outer shell / inner hull is breached [m] (+inf: no such plating)
CP_BREACH_INNER = _s.take()
N_CASE = _s.n

# ---------------------------------------------------------------- bow shapes and the bow table
BOW_PARABOLOID = 0          # closed form from SH_BOW_A … SH_TIP_Z
BOW_TABLE = 1               # a front table (collsim.bows) in the bow table from SH_BOW_TAB
# one block per distinct table bow in the flat bow table: this header, then the bicubic
# coefficients a[p, q] of each cell ((n_z − 1)·(n_y − 1)·16, cell (i, j) at 16·(i·(n_y − 1) + j)),
# then the node values of F (n_z·n_y) and of the described margin M (n_z·n_y), row i = z_i, then a
# lower bound of F over each cell ((n_z − 1)·(n_y − 1), in the coefficients' order), then the
# bounds of blocks of BT_BLOCK × BT_BLOCK (the scans skip a block whose bound cannot matter): of the
# node blocks (nodes i in [BT_BLOCK·I, BT_BLOCK·(I + 1)), ⌈n_z/BT_BLOCK⌉·⌈n_y/BT_BLOCK⌉ of them,
# row-major) the least and then the largest node F, of the cell blocks (⌈(n_z − 1)/BT_BLOCK⌉·
# ⌈(n_y − 1)/BT_BLOCK⌉) the least of their cells' lower bounds
_s = _Slots()
BT_NY = _s.take()           # nodes along y (y_j = j·h_y, y >= 0: the bow is mirror symmetric)
BT_NZ = _s.take()           # nodes along z (z_i = z_0 + i·h_z, body frame)
BT_HY = _s.take()
BT_Z0 = _s.take()
BT_HZ = _s.take()
BT_XREF = _s.take()         # body x of the foremost point; the front is x = x_ref − F(y, z)
BT_DEV = _s.take()          # bound of |F − the bilinear interpolant of its cell's corners| over every cell [m]
BT_HEAD = _s.n
BT_CELL = 16                # coefficients per cell
BT_BLOCK = 8                # nodes (cells) along each side of a block of the scans' bounds

# ---------------------------------------------------------------- state-space memory blocks
# one row per real block (1 or 2 states) of a fitted retardation function K_ij: input ν_j, output
# μ_i = C·x (a coupling appears twice: i ← j and j ← i)
_s = _Slots()
SS_OUT = _s.take()          # DOF receiving μ (0-based)
SS_IN = _s.take()           # DOF whose velocity drives the block
SS_SIZE = _s.take()         # 1 or 2 states
SS_A = _s.take(4)           # A (row-major 2×2; a11 only for size 1)
SS_B = _s.take(2)
SS_C = _s.take(2)
N_SS = _s.n

# ---------------------------------------------------------------- state vector
# within a ship's block: position of the COG (inertial), Euler angles, body-frame velocities ν
_s = _Slots()
S_X, S_Y, S_Z, S_PHI, S_THETA, S_PSI = (_s.take() for _ in range(6))
S_NU = _s.n                 # ν = (u, v, w, p, q, r)
S_U, S_V, S_W, S_P, S_Q, S_R = (_s.take() for _ in range(6))
N_SHIP_STATE = _s.n
# components of a 6-vector in ν's order: a generalised force (wrench) X, Y, Z, K, M, N about the COG
# in the body frame, or a generalised momentum
G_X, G_Y, G_Z, G_K, G_M, G_N = range(6)
N_DOF = 6
_s = _Slots()
ST_A = _s.take(N_SHIP_STATE)  # offset of ship A's states
ST_B = _s.take(N_SHIP_STATE)  # offset of ship B's states
W_CONTACT = _s.take()       # energy absorbed by the contact (normal + friction) [J]
W_FRICTION = _s.take()      # of which friction [J]
W_DRAG_A = _s.take()        # work of drag and surge friction on A [J]
W_DRAG_B = _s.take()
W_REST_A = _s.take()        # work against hydrostatic restoring (stored energy) [J]
W_REST_B = _s.take()
W_RAD_A = _s.take()         # radiation damping work of the memory force [J]
W_RAD_B = _s.take()
W_SLOSH = _s.take()         # work of the sloshing dampers [J]
W_BEND = _s.take()          # work of the hull-girder modal damping [J]
W_CRUSH = _s.take()         # work of the normal tractions on the crushing parts of the elements [J]
BEAM_P = _s.take()          # modal coordinate p of B's first bending mode [m]
BEAM_PD = _s.take()         # ṗ [m/s]
N_STATE = _s.n              # fixed part; then 2 states (ξ, ξ̇) per sloshing oscillator, A's first
N_ERR_STATE = 2 * N_SHIP_STATE  # states entering the DP5 error norm (the ships' motions)

# ---------------------------------------------------------------- held forces (per step)
_s = _Slots()
HF_CONTACT_A = _s.take(6)   # contact wrench on A, A body frame (F, G about COG)
HF_CONTACT_B = _s.take(6)   # contact wrench on B, B body frame
HF_FRICTION_A = _s.take(6)  # friction part of the contact wrench on A
HF_FRICTION_B = _s.take(6)
HF_CRUSH_A = _s.take(6)     # crushing part of the normal contact wrench on A (no springback, no friction)
HF_CRUSH_B = _s.take(6)
HF_DRAG_A = _s.take(6)      # drag wrench on A
HF_DRAG_B = _s.take(6)
HF_VREG = _s.take()         # friction regularisation speed [m/s]
HF_RAD_A = _s.take(6)       # radiation memory force on A, −∫K(t−τ)ν(τ)dτ, body frame (held)
HF_RAD_B = _s.take(6)
N_HELD = _s.n

# ---------------------------------------------------------------- contact diagnostics
_s = _Slots()
CD_NSUM = _s.take()         # Σ σ·m·|S| over elements: scalar normal-force sum [N]
CD_FN = _s.take()           # force on B along the side's inward normal [N]
CD_FT = _s.take()           # tangential (in-plane) force on B [N]
CD_FX = _s.take(3)          # force on B, B frame [N]
CD_MX = _s.take(3)          # moment on B about its COG, B frame [N m]
CD_PEN = _s.take()          # penetration: deepest bulb point below the side plane [m]
CD_TIP_X = _s.take()        # tip in B frame: x from midship [m]
CD_TIP_Y = _s.take()        # tip depth below the side plane [m]
CD_TIP_Z = _s.take()        # tip height above B's keel [m]
CD_OVERRUN = _s.take()      # 1.0 if the side reaches the bulb's usable length
CD_GRID_OUT = _s.take()     # 1.0 if the contact left the crush grid
CD_ACTIVE = _s.take()       # number of elements carrying traction
CD_DX_MIN = _s.take()       # extents of the elements crushing foam in this evaluation (B frame,
CD_DX_MAX = _s.take()       #  x from midship, z above keel); +inf/-inf when none
CD_DZ_MIN = _s.take()
CD_DZ_MAX = _s.take()
CD_VN = _s.take()           # normal approach speed of the deepest bulb point [m/s] (+ = inwards)
CD_QX = _s.take(3)          # deepest bulb point, A body frame [m]
CD_VISITED = _s.take()      # columns visited (a paraboloid: the bounding box of its immersed cap; a table: its rows' ranges)
CD_SKIPPED = _s.take()      # of them, columns passed over (bounded to carry nothing: contact.skip_bound)
N_DIAG = _s.n

# ---------------------------------------------------------------- contact scratch
# one float array per case, written by contact_eval at each evaluation: the relative pose and
# velocity field in A's frame (``contact_frame``), the per-evaluation constants of the bulb, and the
# accumulators of the column loop.  ``friction_vreg`` reads CS_T, CS_NA of the last evaluation.
_s = _Slots()
CS_T = _s.take(3)           # A's COG in B's frame [m]
CS_Q0 = _s.take(3)          # grid origin relative to A's COG, A frame [m]
CS_E1 = _s.take(3)          # grid vectors e1, e2, the column direction d0 and the side's inward
CS_E2 = _s.take(3)          #  normal N, in A's frame
CS_DA = _s.take(3)
CS_NA = _s.take(3)
CS_RABT = _s.take(3)        # R_BAᵀ t: A's COG in B's frame, expressed in A's axes [m]
CS_VB = _s.take(3)          # B's velocity and angular velocity in A's axes
CS_OB = _s.take(3)
CS_U0 = _s.take(3)          # relative velocity of B's material at A's COG, A frame [m/s]
CS_W = _s.take(3)           # relative angular velocity, A frame [rad/s]: v(q) = U0 + W × q
CS_QM = _s.take(3)          # deepest bulb point along the side normal, A frame [m]
CS_RHO = _s.take()          # sqrt((n_y a)² + (n_z b)²): depth gain per unit section radius
CS_NCX = _s.take()          # n_x·c: depth loss per unit radius² [m]
CS_RM = _s.take()           # normalised radius of the deepest point
CS_D0 = _s.take()           # depth of the bulb tip below the (deflected) side plane [m]
CS_DEPTH_O = _s.take()      # depth of the grid origin [m]
CS_NE1 = _s.take()          # N·e1, N·e2, N·d0: depth per unit u, w and column length
CS_NE2 = _s.take()
CS_COSA = _s.take()
CS_ALPHA = _s.take()        # c·(d_y²/a² + d_z²/b²): quadratic coefficient of the column–face solve
CS_IA2 = _s.take()          # 1/a², 1/b² of the bulb [1/m²]
CS_IB2 = _s.take()
CS_H11 = _s.take()          # Hessian of the bulb's g: diag(0, 2c/a², 2c/b²) [1/m]
CS_H22 = _s.take()
CS_F = _s.take(3)           # accumulators (A frame, about A's COG): total contact force and moment,
CS_M = _s.take(3)
CS_FF = _s.take(3)          #  their friction part,
CS_FM = _s.take(3)
CS_CF = _s.take(3)          #  and the crushing part of the normal tractions
CS_CM = _s.take(3)
CS_NSUM = _s.take()         # Σ σ·m·|S| [N]
CS_ACTIVE = _s.take()       # elements carrying traction
CS_XMIN = _s.take()         # extents of the crushing elements (B frame, x from midship, z above keel)
CS_XMAX = _s.take()
CS_ZMIN = _s.take()
CS_ZMAX = _s.take()
CS_DN = _s.take(6)          # scratch of the point mobility (friction_vreg)
CS_DOFF = _s.take()         # depth offset: depth(q) = N_A·q + CS_DOFF [m]
CS_PEN = _s.take()          # table bows: depth of the deepest front point below the side plane [m]
CS_BEYOND = _s.take()       # table bows: columns whose front beyond the described bow is in the side
CS_RUPTURED = _s.take(2)    # how far the outer shell / inner hull has ruptured, 0 … 1 (its layer crushes at
                            #  p + r·(residual − p); fractional within the step that crosses the breach depth)
CS_RUPT_N = _s.take(2)      # evaluations near its breach depth at which its layers' volumes were recorded
CS_LAYER_V = _s.take(MAX_LAYERS)    # per layer: volume crushed at its intact pressure [m3] (its plating's rupture on)
CS_LAYER_V0 = _s.take(MAX_LAYERS)   #  its crushed volume before this evaluation's grid update (scratch)
CS_LAYER_H1 = _s.take(MAX_LAYERS)   #  its crushed volume after the last two evaluations near the breach [m3]
CS_LAYER_H2 = _s.take(MAX_LAYERS)
CS_LAYER_TMP = _s.take(MAX_LAYERS)  # scratch of the layers' volumes
CS_SKIP_M = _s.take()       # motion budgets (contact.skip_budget): how far the bow's tip has moved relative to B's
CS_SKIP_W = _s.take()       #  side [m], how far the bow has turned [rad], summed over the updates
CS_SKIP_DM = _s.take()      # what the two budgets grew by at the last update [m], [rad]
CS_SKIP_DW = _s.take()
CS_SKIP_TIP = _s.take(3)    # the bow's tip in B's frame at the last update [m]
CS_SKIP_R = _s.take(9)      # R_BA at the last update (row-major)
CS_SKIP_N = _s.take()       # updates so far
CS_SKIP_BEND = _s.take()    # the girder's deflection at the contact at the last update [m]
CS_SKIPPED = _s.take()      # columns passed over in this evaluation
CS_MEMBER_E = _s.take(2)    # a double hull's webs', stringers' crushing work so far [J]: Σ over the updates of q × the
                            #  measure of their loaded traces across each advancing column × its advance (contact.member_lines)
N_CS = _s.n
CS_TABLE = N_CS             # table bows: the bow's block of the bow table (BT_*) follows, copied per case

# ---------------------------------------------------------------- rotation scratch (Rs[k], 3×3 each)
R_A = 0                     # A body → inertial
R_B = 1                     # B body → inertial
R_BA = 2                    # A body → B body, R_Bᵀ R_A
N_ROT = 3

# ---------------------------------------------------------------- right-hand-side scratch (wk)
_s = _Slots()
WK_REST_A = _s.take(6)      # restoring wrench on A, B
WK_REST_B = _s.take(6)
WK_TOT_A = _s.take(6)       # total external wrench on A, B at this stage
WK_TOT_B = _s.take(6)
WK_SLO_A = _s.take(6)       # wrench of the sloshing masses on A, B
WK_SLO_B = _s.take(6)
WK_RAD_A = _s.take(6)       # radiation memory force acting at this stage
WK_RAD_B = _s.take(6)
WK_MOM_A = _s.take(6)       # momentum of the sloshing masses moving with their tanks (gyroscopic terms)
WK_MOM_B = _s.take(6)
N_WK = _s.n

# ---------------------------------------------------------------- run tracker (one per case)
# maxima, the damage box and counters kept over the steps of a case (simulate_case's bookkeeping)
_s = _Slots()
TR_E0 = _s.take()           # available energy [J]
TR_STARTED = _s.take()      # 1.0 once the contact has started
TR_T_FIRST = _s.take()      # first and last step time with contact force [s]
TR_T_LAST = _s.take()
TR_N_HIST = _s.take()       # rows of the tip history
TR_WMAX = _s.take()         # maximum of the cumulative contact work [J]
TR_MAX_FN = _s.take()       # peak normal and tangential force [N]
TR_MAX_FT = _s.take()
TR_MAX_PEN = _s.take()      # maximum penetration [m]
TR_XMIN = _s.take()         # damage box (B frame, x from midship, z above keel) [m]
TR_XMAX = _s.take()
TR_ZMIN = _s.take()
TR_ZMAX = _s.take()
TR_SLIDE = _s.take()        # tip path length parallel to the side [m]
TR_MAX_ERR = _s.take()      # maximum DP5 error norm
TR_MAX_BAL = _s.take()      # maximum |energy balance residual|
TR_MAX_WAVE = _s.take()     # maximum sloshing wall elevation / freeboard
TR_MAX_BEND = _s.take()     # maximum |bending deflection| at the contact [m]
TR_COLUMNS = _s.take()      # contact columns visited, summed over the steps
TR_ACTIVE = _s.take()       # loaded elements, summed over the steps
TR_SKIPPED = _s.take()      # columns passed over, summed over the steps
TR_TS_ROWS = _s.take()      # time-series rows written
TR_PEN_PREV = _s.take()     # penetration and its evaluation time at the previous step [m, s]
TR_TE_PREV = _s.take()
TR_W_PREV = _s.take()       # cumulative contact work at the previous step [J]
TR_BREACH_T = _s.take(2)    # outer, inner breach: time [s] (NaN: not breached)
TR_BREACH_E = _s.take(2)    # deformation energy at that time [J]
N_TR = _s.n

# ---------------------------------------------------------------- contact grid geometry
_s = _Slots()
GG_O = _s.take(3)           # grid origin in B frame (initial contact point) [m]
GG_E1 = _s.take(3)          # in-plane unit vectors of the grid (B frame)
GG_E2 = _s.take(3)
GG_D0 = _s.take(3)          # column direction: A's bulb axis at t = 0, in B frame
GG_N = _s.take(3)           # side's inward unit normal (B frame)
GG_PLANE = _s.take()        # plane offset: depth(p) = N·p + PLANE
GG_U0 = _s.take()           # lower corner of the grid in (u, w) [m]
GG_W0 = _s.take()
GG_DU = _s.take()           # cell size [m]
GG_DW = _s.take()
GG_NU = _s.take()           # number of cells
GG_NW = _s.take()
GG_Z_KEEL = _s.take()       # B's keel and deck, B frame z [m]
GG_Z_DECK = _s.take()
GG_PHI_C = _s.take()        # bending mode shape φ at the current contact point (set by each contact evaluation)
GG_ROW_LO = _s.take()       # the crush grid's rows set up so far, [GG_ROW_LO, GG_ROW_HI) (contact.ready_rows);
GG_ROW_HI = _s.take()       #  the others are never read
N_GRID = _s.n

# ---------------------------------------------------------------- crush history, per column (i, j)
_s = _Slots()
GR_DEPTH = _s.take()        # deepest depth the front reached [m]
GR_SECTION = _s.take()      # part of the column's section crushed (< 1 where a table bow's lid crossed it)
GR_SKIP = _s.take()         # the column carries nothing while M_v − M_w·GR_SKIP_R is below this [m] (contact.skip_bound)
GR_SKIP_R = _s.take()       # minus the lever arm R of the bow's rotation in that test [m] (negative: VIRGIN, as
                            #  the grid starts, never passes a column over)
N_GRID_FIELDS = _s.n

# ---------------------------------------------------------------- result row
_s = _Slots()
OUT_AVAILABLE = _s.take()
OUT_DEFORMATION = _s.take()
OUT_PLASTIC = _s.take()
OUT_ELASTIC = _s.take()
OUT_FRICTION = _s.take()
OUT_KE_A = _s.take()
OUT_KE_B = _s.take()
OUT_RAD_A = _s.take()
OUT_RAD_B = _s.take()
OUT_DRAG_A = _s.take()
OUT_DRAG_B = _s.take()
OUT_RESTORING = _s.take()
OUT_SLOSHING = _s.take()
OUT_BENDING = _s.take()
OUT_BALANCE = _s.take()
OUT_MAX_ERR = _s.take()
OUT_MAX_PEN = _s.take()
OUT_DX_MIN = _s.take()
OUT_DX_MAX = _s.take()
OUT_DLEN = _s.take()
OUT_DZ_MIN = _s.take()
OUT_DZ_MAX = _s.take()
OUT_TIP_X_END = _s.take()
OUT_TIP_Y_END = _s.take()
OUT_MAX_FN = _s.take()
OUT_MAX_FT = _s.take()
OUT_CONTACT_DUR = _s.take()
OUT_SLIDE = _s.take()
OUT_END_TIME = _s.take()    # time at which the run ended [s]
OUT_N_STEPS = _s.take()
OUT_TS_ROWS = _s.take()     # rows written to the time series
OUT_MAX_BALANCE = _s.take() # max |balance residual| over the run (relative)
OUT_MAX_WAVE = _s.take()    # max sloshing wall elevation / tank freeboard (> 1: reaches the roof)
OUT_MAX_BEND = _s.take()    # max |bending deflection| at the contact point [m]
OUT_COLUMNS = _s.take()     # contact columns visited over the run (work counter for benchmarks)
OUT_ACTIVE = _s.take()      # contact elements that carried traction, summed over the steps
OUT_SKIPPED = _s.take()     # of the columns visited, those passed over (contact.skip_bound), summed over the steps
OUT_CRUSH_WORK = _s.take()  # work of the crushing tractions [J] (σ_c × crushed volume, if exact)
OUT_CRUSHED_VOLUME = _s.take()  # side material the bow passed through, from the crush history [m3]
OUT_MEMBER_E = _s.take(N_MEMBERS)  # Σ pressure × crushed volume of the layers of each member type [J]
OUT_PLATING_V = _s.take(2)  # volume crushed in the outer shell's / inner hull's layers [m3] (0: no such plating)
OUT_BREACH = _s.take(2)     # outer, inner: 1.0 breached, 0.0 not, NaN no such plating
OUT_BREACH_T = _s.take(2)   # time of the breach [s] (NaN: none)
OUT_BREACH_PEN = _s.take(2) # penetration at the breach [m]
OUT_BREACH_E = _s.take(2)   # deformation energy at the breach [J]
N_OUT = _s.n

PATH_N = 64                 # points of the resampled penetration path

# ---------------------------------------------------------------- time series columns
_s = _Slots()
TS_T = _s.take()
TS_A = _s.take(12)          # A: x y z φ θ ψ u v w p q r (inertial position, Euler angles, body velocities)
TS_B = _s.take(12)          # B: same
TS_FN = _s.take()
TS_FT = _s.take()
TS_FX = _s.take(3)          # contact force on B, B frame
TS_MX = _s.take(3)          # contact moment on B about its COG, B frame
TS_PEN = _s.take()
TS_TIP_X = _s.take()
TS_TIP_Y = _s.take()
TS_E_DEF = _s.take()        # cumulative contact work
TS_E_FRIC = _s.take()
TS_E_KIN_A = _s.take()
TS_E_KIN_B = _s.take()
TS_E_RAD_A = _s.take()
TS_E_RAD_B = _s.take()
TS_E_DRAG_A = _s.take()
TS_E_DRAG_B = _s.take()
TS_E_REST = _s.take()
TS_E_SLOSH = _s.take()
TS_E_BEND = _s.take()
TS_BALANCE = _s.take()
TS_BEAM_P = _s.take()       # modal coordinate of B's bending mode
TS_BEAM_PD = _s.take()
TS_BEND_DEFL = _s.take()    # bending deflection at the contact point, φ(x_c)·p
TS_V_MID = _s.take()        # B's sway velocity at midship, bending included
TS_WAVE = _s.take()         # max sloshing wall elevation / freeboard
N_TS = _s.n

# ---------------------------------------------------------------- status codes
STATUS_OK = 0
STATUS_NON_FINITE = 1
STATUS_ROLL_LIMIT = 2
STATUS_BOW_OVERRUN = 3
STATUS_MAX_DURATION = 4
STATUS_GRID_EXCEEDED = 5
STATUS_NO_CONTACT = 6
STATUS_SLOSH_ROOF = 7       # ran to the end, but the sloshing reached a tank roof: linear model invalid
STATUS_BALANCE = 8          # ran to the end, but the energy balance residual exceeded BALANCE_LIMIT
STATUS_GLANCING = 9         # not run: at this angle the bulb's rim (its usable length) meets the side first
STATUS_NAMES = ("ok", "non_finite", "roll_limit", "bow_overrun", "max_duration", "contact_grid_exceeded",
                "no_contact", "sloshing_roof", "energy_balance", "glancing_angle")
#: largest |energy balance residual| / available energy of a trusted case (the step did not resolve it)
BALANCE_LIMIT = 0.005

del _s
