/* scpcore: deterministic robot simulation and rendering for Sensory Commutativity experiments.
 *
 * The one public C header. Conventions (kept simple so cffi's cdef can read the declarations):
 *  - every symbol starts with scp_, every constant with SCP_; no struct is passed by value;
 *  - every fallible call returns scp_status; scp_last_error() gives a thread-local message that names the
 *    offending input;
 *  - option structs are filled by scp_*_options_default() and only ever grow by new trailing fields;
 *  - outputs go to caller buffers whose sizes are passed explicitly; no call returns a pointer into a cache;
 *  - scp_model is immutable once created and may be shared by threads; scp_world and scp_renderer are
 *    used by one thread at a time. A world or renderer keeps its model alive, so free order does not matter;
 *  - *_free(NULL) is a no-op.
 */
#ifndef SCPCORE_SCPCORE_H
#define SCPCORE_SCPCORE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- status and version */

typedef enum scp_status {
    SCP_OK = 0,
    SCP_ERR_INVALID_ARGUMENT = 1, /* a value, shape, size, name or index outside what is accepted */
    SCP_ERR_IO = 2,               /* a file that cannot be read or written */
    SCP_ERR_PARSE = 3,            /* malformed URDF or scene JSON (the message has file and line) */
    SCP_ERR_GL = 4,               /* no OpenGL context could be started, or a GL call failed */
    SCP_ERR_STATE = 5,            /* a state buffer that is truncated, corrupt or from another model */
    SCP_ERR_OUT_OF_MEMORY = 6,
    SCP_ERR_INTERNAL = 7          /* a bug: please report the message */
} scp_status;

/* Library version "MAJOR.MINOR.PATCH"; the Python package refuses a library of another version. */
const char* scp_version(void);

/* Message of the last failed call on this thread ("" when none). Valid until the next scp_ call here. */
const char* scp_last_error(void);

/* Constant name of a status, e.g. "SCP_ERR_PARSE". */
const char* scp_status_name(scp_status status);

/* ---------------------------------------------------------------- model (immutable) */

typedef struct scp_model scp_model;

/* Which elements of the scene file a model keeps. The reduced scenes are the controls of an SC-experiment:
 * the same robot, start and actions in a world with less in it, so that what the scene adds can be told from
 * what the robot does on its own. */
typedef enum scp_scene_content {
    SCP_SCENE_ALL = 0,                /* every element of the scene file */
    SCP_SCENE_STATIC = 1,             /* the movable objects removed: floor, walls, furniture and fixtures stay */
    SCP_SCENE_FLOOR = 2               /* only the floor elements: a world-free control */
} scp_scene_content;

/* What an action value a in [-1, 1] commands on its DOF for the action's duration T (steps_per_action steps). */
typedef enum scp_action_interface {
    SCP_ACTIONS_VELOCITY = 0,         /* velocity target a * max_velocity; the drive tracks the integral of its
                                         targets with a bounded lag (at most 0.05 s of travel, or 2 v^2 / a for an
                                         acceleration-limited drive), so travel it cannot follow is lost */
    SCP_ACTIONS_POSITION = 1          /* the commanded position moves by a * max_velocity * T (within the joint's
                                         limits); the drive goes there at most at max_velocity, under the same
                                         effort (and acceleration) limits, however far behind it falls */
} scp_action_interface;

/* The robot description formats scp_model_options.robot_path may be in, index 0 .. scp_robot_format_count() - 1,
 * each by the extension its file name ends with (".urdf"). The strings are static; NULL (and an error message)
 * for an index out of range. */
int32_t scp_robot_format_count(void);
const char* scp_robot_format_extension(int32_t index);

typedef enum scp_solver_kind {
    SCP_SOLVER_SEQUENTIAL_IMPULSE = 0, /* Bullet's projected Gauss-Seidel: solver_iterations sweeps over the rows
                                          (with an early exit at solver_residual) */
    SCP_SOLVER_DIRECT = 1,             /* each island's rows as one mixed LCP, solved by Dantzig pivoting (Bullet's
                                          MLCP solver; every row keeps its own CFM); where pivoting fails, that
                                          island step falls back to sequential impulse (counted in
                                          scp_physics_counters.solver_fallbacks) */
    SCP_SOLVER_GENERALIZED = 2         /* the robot in generalized coordinates (floating base + joints, mass matrix
                                          by composite rigid bodies) and each object as a free body, on Bullet's
                                          collision detection; each island's motor, limit and contact rows solved
                                          by Newton's method on the soft-constraint problem with Bullet's row
                                          targets and CFM (physics/generalized_stepper.h). No rolling or spinning
                                          friction. solver_iterations and solver_residual do not apply */
} scp_solver_kind;

/* The shape of the friction limit on a contact (scp_model_options.friction_shape). */
typedef enum scp_friction_shape {
    SCP_FRICTION_SOLVER_DEFAULT = 0, /* each solver's own: under sequential impulse the robot's contacts have
                                        Bullet's implicit circular cone (both friction impulses scaled back onto
                                        the circle of radius mu times the normal impulse) and the other contacts a
                                        box; the direct solver's pivoting and the generalized solver bound each
                                        of the two friction directions on its own (a box) on every contact (the
                                        direct solver's fallback to sequential impulse has the circle) */
    SCP_FRICTION_BOX = 1             /* a box on every contact, the robot's too (Bullet's
                                        SOLVER_DISABLE_IMPLICIT_CONE_FRICTION under sequential impulse and the
                                        direct solver's fallback; what the generalized solver always does) */
} scp_friction_shape;

/* How the robot's joints are driven (scp_model_options.drives). Each profile but the first reads the robot's drive
 * description, a JSON file beside the robot file with its extension replaced by ".drives.json" (schema and sources:
 * docs/drives.md); its text is part of the model's fingerprint. */
typedef enum scp_drive_profile {
    SCP_DRIVES_URDF = 0,  /* the robot file's own drives: velocity steps at its effort limits, its <drive
                             max_acceleration> ramps, held positions tracked against creep (every release before
                             0.13) */
    SCP_DRIVES_PAPER = 1, /* the simulator the SCP paper used (iGibson on pybullet): velocity control of every
                             driven joint with pybullet's default force (100,000 N or N m), no ramp and no position
                             term; the description's "paper" section, where there is one, names a robot variant
                             (the simulator's masses and limits where they differ from the robot file) */
    SCP_DRIVES_REAL = 2   /* the real robot's controllers, from the description's "real" section (required): a
                             differential-drive base as a twist clamped and slew-limited, joints tracking an
                             acceleration-limited reference with velocity feed-forward, or velocity drives at
                             the real limits; velocity actions only */
} scp_drive_profile;

/* scp_model_options.contact_stiffness: the solver's own default (see there). */
#define SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT (-1.0)
/* A row stiffness of 0 (contact_stiffness, friction_stiffness): rigid, no compliance. */
#define SCP_STIFFNESS_RIGID (0.0)

typedef struct scp_model_options {
    const char* robot_path;       /* robot description file; required. The loader is chosen by its extension, see
                                     scp_robot_format_extension */
    const char* scene_path;       /* scene JSON (schema in assets/scenes/README.md); NULL: a bare floor */
    const char* camera_link;      /* link whose +x axis the camera looks along; default "eyes" */
    const char* dofs;             /* comma-separated joint names to act on, in this order; NULL or "": every
                                     non-fixed joint of the URDF, in URDF order */
    double physics_dt;            /* seconds per physics step; default 1/240 */
    int32_t steps_per_action;     /* physics steps one action lasts; default 24 (0.1 s) */
    int32_t solver;               /* an scp_solver_kind; default SCP_SOLVER_SEQUENTIAL_IMPULSE */
    int32_t solver_iterations;    /* sequential-impulse iterations per step, at most (the direct solver's
                                     fallback too); default 50 */
    double solver_residual;       /* early-exit residual of the solver; default 1e-7 (pybullet's) */
    double solver_warm_start;     /* fraction of the last step's impulse each motor, joint-limit and robot contact
                                     row starts from (Bullet's articulated warm starting), in [0, 1]. A held
                                     robot needs nearly the same impulses every step, so starting from them
                                     lands closer to the converged solution in fewer iterations. 0: every step
                                     starts cold (before 0.4). Every restore starts cold. Default 1 */
    int32_t solver_motor_sweeps;  /* sweeps over the motor and joint-limit rows in each solver iteration (Bullet's
                                     m_numNonContactInnerIterations), in [1, 1000]. More sweeps solve those rows
                                     closer to exactly against the contacts of the moment; measured at 4 and 40
                                     they cut the iterations by 23-25 % but cost more than they save
                                     (docs/benchmarks.md). Default 1 */
    double friction_stiffness;    /* N/m: every friction row is a spring of this stiffness and a damper of stiffness
                                     x constraint_time_constant (with the default 1/60 s, 8e4 N s/m): a tangential
                                     contact compliance, stiffer than a car tyre sideways (of the order of 1e5
                                     N/m). It makes the split of friction between two wheels on one rigid axle
                                     unique; SCP_STIFFNESS_RIGID (0): rigid rows (Bullet's default), where the
                                     solver may let the wheels fight. Each step's constraint force mixing is
                                     1 / (stiffness (dt + time constant)): at 1/240 s 1e-5, the value of 0.21 and
                                     before. Default 4.8e6 */
    double contact_stiffness;     /* N/m: every normal contact row (but a link's own <contact><stiffness/>) is a
                                     spring of this stiffness and a damper of stiffness x constraint_time_constant;
                                     SCP_STIFFNESS_RIGID (0): rigid. Redundant contacts (four corners of a box on
                                     the floor) make the direct solver's system singular, where its pivoting fails
                                     and falls back; a stiff but finite contact makes it regular. Default
                                     SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT: rigid under sequential impulse and the
                                     generalized solver, 4.8e10 under the direct solver (constraint force mixing
                                     1e-9 at 1/240 s) */
    double generalized_softness;  /* SCP_SOLVER_GENERALIZED only: the regularisation of the rows Bullet solves without
                                     constraint force mixing (motors, limits, rigid contacts), as a fraction of
                                     each row's inverse effective mass, in [1e-12, 1]. Smaller is closer to rigid
                                     rows and needs more Newton steps per solve; at 1e-6 an arm pushing a wall
                                     below friction slid the base 0.47 mm in 2 s, at 1e-3 0.006 mm (as the
                                     default solver), and 1e-3 was the closer to the accuracy reference
                                     (studies/generalized_solver). Default 1e-3 */
    double gravity;               /* m/s^2 along -z; default 9.81 */
    double motor_effort_scale;    /* multiplies each URDF effort limit used as motor force; default 1 */
    int32_t self_collision;       /* 1: robot links collide with each other (adjacent and initially touching
                                     pairs excluded); default 1 */
    uint64_t scene_seed;          /* 0: movable objects where the scene file puts them (default); otherwise each
                                     is moved to a random clear place and yaw on the surface it rests on */
    int32_t fixed_base;           /* 1: weld the URDF's root link to the world (pybullet's useFixedBase), for
                                     arms without a "world" link; its mass then does not matter. 0 (default):
                                     fixed only when a fixed joint attaches the root to a link named "world" */
    double base_pose[4];          /* x, y, z (m) and yaw (rad) of a fixed base in the scene, where reset puts it
                                     (the sampler places a fixed base itself, see scp_sampler_options); composed
                                     with a "world" joint's origin. Only for fixed-base robots; default 0 */
    int32_t scene_content;        /* an scp_scene_content (an int, as MuJoCo keeps its enum options, so that any
                                     value can be checked); default SCP_SCENE_ALL */
    int32_t action_interface;     /* an scp_action_interface; default SCP_ACTIONS_VELOCITY (velocity targets, as
                                     in the simulator the paper used) */
    double camera_offset[6];      /* the camera's pose in camera_link's frame: x, y, z (m), then roll, pitch, yaw
                                     (rad, applied about x, then y, then z); it looks along its own +x with +z up.
                                     For links whose origin is inside the robot. Default 0: the link's origin and
                                     axes */
    int32_t drives;               /* an scp_drive_profile; default SCP_DRIVES_URDF */
    const char* grip_link;        /* the link the grip point is fixed in (where tasks measure the gripper), at
                                     grip_offset. NULL or "" (default): the robot's grip description
                                     ("<robot file stem>.grip.json" beside it, docs/rl.md), else the origin of
                                     the deepest link */
    double grip_offset[3];        /* x, y, z (m) in grip_link's frame; only with grip_link; default 0 */
    int32_t friction_shape;       /* an scp_friction_shape; default SCP_FRICTION_SOLVER_DEFAULT. A box lets a
                                     contact hold up to sqrt(2) times mu times its normal force along a diagonal
                                     of its friction directions (which Bullet picks from the normal alone), a
                                     circle the same in every direction (studies/generalized_solver). With a
                                     box, sequential impulse solves no rolling or spinning friction (refused) */
    double constraint_time_constant; /* s: how fast contacts, joint limits and friction anchors take back their
                                     position error, the damping of each compliant row over its stiffness. Each
                                     step takes back dt / (dt + time constant) of it (Bullet's error reduction
                                     erp, erp2 and frictionERP: 0.2 at 1/240 s, as before 0.22), so the model does
                                     not change with its step (docs/physics.md, "The model in physical units").
                                     Default 1/60 */
} scp_model_options;

/* The kind of value a model option holds (scp_model_option_info.kind). */
typedef enum scp_option_kind {
    SCP_OPTION_TEXT = 0,    /* const char*: NULL or a string */
    SCP_OPTION_REAL = 1,    /* double */
    SCP_OPTION_INTEGER = 2, /* int32_t */
    SCP_OPTION_SEED = 3,    /* uint64_t, every value accepted */
    SCP_OPTION_SWITCH = 4,  /* int32_t, 0 or 1 */
    SCP_OPTION_CHOICE = 5,  /* int32_t, a constant of the enumeration scp_model_option_info.enum_type names */
    SCP_OPTION_REALS = 6    /* double[length] */
} scp_option_kind;

/* Which fingerprint of scp_model_info an option enters (scp_model_option_info.fingerprint). */
typedef enum scp_option_fingerprint {
    SCP_OPTION_NOT_HASHED = 0,      /* it changes what is rendered or measured, not the physics */
    SCP_OPTION_HASHED_CONTENTS = 1, /* what it names is hashed: the robot and scene files' text, the DOFs' joints */
    SCP_OPTION_HASHED_ROBOT = 2,    /* robot_fingerprint (and so fingerprint) */
    SCP_OPTION_HASHED_SCENE = 3     /* fingerprint only */
} scp_option_fingerprint;

/* One scp_model_options field as the engine declares it: what scp_model_options_default gives it, what
 * scp_model_create accepts and how the fingerprints hash it. The strings are static. */
typedef struct scp_model_option_info {
    const char* name;             /* the field's name */
    int32_t kind;                 /* an scp_option_kind */
    int32_t length;               /* elements of an SCP_OPTION_REALS field; 1 otherwise */
    double minimum;               /* REAL, INTEGER, and REALS elements before split: accepted from minimum (or
                                     above it, when minimum_open) to maximum, both finite unless infinite here */
    double maximum;
    int32_t minimum_open;
    int32_t split;                /* REALS: the first element checked against rest_minimum .. rest_maximum */
    double rest_minimum;
    double rest_maximum;
    int32_t has_sentinel;         /* 1: the value sentinel (outside the range) is also accepted: the engine chooses */
    double sentinel;
    const char* enum_type;        /* CHOICE: the enumeration's C name ("scp_solver_kind"); "" otherwise */
    const char* enum_prefix;      /* CHOICE: what its constants' names begin with ("SCP_SOLVER_"); "" otherwise */
    const char* unit;             /* "s", "m/s^2", ...; "" where none */
    int32_t required;             /* TEXT: 1 if NULL or "" is refused */
    int32_t fingerprint;          /* an scp_option_fingerprint */
    int32_t hashed_since_start;   /* 1: always hashed; 0: added later, hashed only where not at before (and only
                                     where it applies: generalized_softness under SCP_SOLVER_GENERALIZED,
                                     friction_shape under the other solvers), so earlier results keep their
                                     fingerprints */
    double before;                /* the physics the option had before it existed */
} scp_model_option_info;

/* The model options, in the order the fingerprints hash them: index 0 .. scp_model_option_count() - 1. */
int32_t scp_model_option_count(void);
scp_status scp_model_option_get_info(int32_t index, scp_model_option_info* out_info);

/* A DOF's joint type (scp_dof_info.type), as the robot file names it. */
typedef enum scp_joint_type {
    SCP_JOINT_REVOLUTE = 0,
    SCP_JOINT_CONTINUOUS = 1,
    SCP_JOINT_PRISMATIC = 2
} scp_joint_type;

typedef struct scp_dof_info {
    scp_joint_type type;
    int32_t has_limits;           /* 0 for continuous joints and revolute joints without limits */
    double lower;                 /* rad or m (meaningful when has_limits) */
    double upper;
    double max_velocity;          /* rad/s or m/s: an action a gives velocity target a * max_velocity */
    double max_effort;            /* N m or N, after motor_effort_scale */
    int32_t body_id;              /* body id of the joint's child link */
} scp_dof_info;

typedef enum scp_body_kind {
    SCP_BODY_ROBOT_LINK = 0,
    SCP_BODY_STATIC = 1,          /* floor, walls, furniture */
    SCP_BODY_MOVABLE = 2          /* dynamic scene objects */
} scp_body_kind;

typedef struct scp_model_info {
    int32_t dof_count;
    int32_t body_count;           /* body ids run 1..body_count; 0 means "nothing" in id images */
    int32_t robot_link_count;     /* robot links are bodies 1..robot_link_count, in URDF order */
    int32_t object_count;         /* movable scene objects */
    int32_t static_count;         /* static scene elements */
    int32_t fixed_base;           /* 1 if the robot's root link is welded to the world */
    int32_t camera_body_id;
    size_t state_size;            /* bytes of a world state of this model */
    int32_t room_count;           /* rooms declared by the scene (the sampler keeps the base inside them) */
    int32_t root_body_id;         /* body id of the URDF root link: the base of a mobile robot */
    uint64_t fingerprint;         /* hash of the robot and scene files and the physics options: equal models
                                     take each other's states, and a run records which model made it */
    int32_t gripper_body_id;      /* the deepest link (end of the longest kinematic chain, first in URDF order on
                                     a tie): the gripper of an arm, what reach starts put near a target */
    uint64_t robot_fingerprint;   /* hash of the robot file, DOFs and physics options, not the scene: models with
                                     equal robot fingerprints take each other's robot states
                                     (scp_world_set_robot_state) */
    int32_t warning_count;        /* lines in scp_model_warning: defaults filled in for what the robot file leaves
                                     out, and movable joints left out of the DOFs */
    int32_t grip_body_id;         /* the link the grip point is fixed in (scp_model_options.grip_link) */
    double grip_offset[3];        /* the grip point in that link's frame, m */
} scp_model_info;

/* Fills every field with its default (the values documented above). */
void scp_model_options_default(scp_model_options* options);
/* Loads the robot and scene files and builds the immutable model (*out_model NULL on failure): everything a world,
 * renderer, pool or environment batch of it shares. */
scp_status scp_model_create(const scp_model_options* options, scp_model** out_model);
/* Releases the caller's reference; worlds and renderers made from the model keep it alive. */
void scp_model_free(scp_model* model);
/* The model's counts, sizes and ids. */
scp_status scp_model_get_info(const scp_model* model, scp_model_info* out_info);

/* Warning i (0 <= i < warning_count), e.g. "robot.urdf:31: continuous joint 'wheel' has no <limit>; using
 * velocity 10 rad/s and effort 100 N m": each default the loader filled in, naming its file line and link or
 * joint. Lives as long as the model; NULL (and an error message) for an index out of range. */
const char* scp_model_warning(const scp_model* model, int32_t index);
/* The robot variant the drive profile loaded (the description's "variant" name, e.g. "igibson"), "" for none;
 * and the description's source and assumption lines for the profile, one line per index (0 <= index <
 * scp_model_drive_note_count): what each number rests on. Live as long as the model. */
const char* scp_model_robot_variant(const scp_model* model);
int32_t scp_model_drive_note_count(const scp_model* model);
const char* scp_model_drive_note(const scp_model* model, int32_t index);
/* Where the grip point came from, one line (the model options, the grip description and its source, or the
 * deepest link). Lives as long as the model. */
const char* scp_model_grip_source(const scp_model* model);
/* The grip point in the root link's frame (x, y, z, m) with the DOFs at dof_positions[dof_count] and every other
 * joint at its zero position: the robot file's forward kinematics, no simulation (a Jacobian by differences). */
scp_status scp_model_grip_point(const scp_model* model, const double* dof_positions, size_t dof_positions_size,
                                double* out_xyz);
/* Names live as long as the model. NULL (and an error message) for an index out of range. */
const char* scp_model_dof_name(const scp_model* model, int32_t dof_index);
const char* scp_model_body_name(const scp_model* model, int32_t body_id);
/* "robot_link", "floor", "wall", "furniture", "fixture" (static) or "object" (movable). */
const char* scp_model_body_category(const scp_model* model, int32_t body_id);
/* A DOF's joint: its type, limits, velocity and effort (scp_dof_info); a body's kind (scp_body_kind). */
scp_status scp_model_get_dof_info(const scp_model* model, int32_t dof_index, scp_dof_info* out_info);
scp_status scp_model_get_body_kind(const scp_model* model, int32_t body_id, scp_body_kind* out_kind);
/* Mass in kg: a movable object's (its scene file's "mass"), a robot link's (its URDF inertial mass); 0 for
 * static elements, which do not move. */
scp_status scp_model_get_body_mass(const scp_model* model, int32_t body_id, double* out_mass);
/* The robot links a DOF moves: its joint's child link and every link below it, as body ids in URDF order
 * (the robot's self-model, as from its kinematics). Writes up to max_links; *out_count gets how many there are. */
scp_status scp_model_get_dof_links(const scp_model* model, int32_t dof_index, int32_t* out_body_ids,
                                   size_t max_links, size_t* out_count);
/* Body id of movable object i (0 <= i < object_count). */
scp_status scp_model_object_body_id(const scp_model* model, int32_t object_index, int32_t* out_body_id);
/* The DOF index of the joint called joint_name, and the body id of the link or scene element called name
 * (SCP_ERR_INVALID_ARGUMENT, naming it, when there is none). */
scp_status scp_model_find_dof(const scp_model* model, const char* joint_name, int32_t* out_dof_index);
scp_status scp_model_find_body(const scp_model* model, const char* name, int32_t* out_body_id);
/* Every robot link pair that never collides, as body ids (first < second), two int32 per pair: links that
 * touch (closer than 5 mm) in the zero pose, and links on the two sides of one moving joint (with whatever
 * rides on them through fixed joints). Writes up to max_pairs pairs; *out_count is the number there are. */
scp_status scp_model_get_never_colliding_pairs(const scp_model* model, int32_t* out_pairs, size_t max_pairs,
                                               size_t* out_count);
/* The scene elements that change on a schedule of simulated time whatever the robot does (a scene file's
 * "schedule": furniture or fixtures, static by ground truth), as body ids in ascending order. Writes up to
 * max_bodies; *out_count gets how many there are. */
scp_status scp_model_get_scheduled_bodies(const scp_model* model, int32_t* out_body_ids, size_t max_bodies,
                                          size_t* out_count);
/* A body's schedule: "none", "colour", "slide" or "swing". NULL (and an error message) for a bad body id. */
const char* scp_model_body_schedule(const scp_model* model, int32_t body_id);

/* ---------------------------------------------------------------- world (mutable simulation) */

typedef struct scp_world scp_world;

/* A pair of bodies that touched during a branch (or since a world's log was cleared): a robot link and a
 * scene element or another robot link (body_a < body_b, body_a a robot link). */
typedef struct scp_contact {
    int32_t body_a;
    int32_t body_b;
    int32_t first_step;               /* physics step of the branch in which they first touched */
    int32_t support;                  /* 1: a support link (wheel, caster) on the floor, the robot standing */
    double max_impulse;               /* largest normal impulse over the pair's contact points in one step, N s */
} scp_contact;

/* A new world of the model, in the initial configuration scp_world_reset puts it in (*out_world NULL on failure). */
scp_status scp_world_create(const scp_model* model, scp_world** out_world);
/* Frees the world (NULL: nothing). */
void scp_world_free(scp_world* world);

/* Back to the model's initial configuration: robot at the origin with all joints at 0 (clamped into
 * limits), objects where the scene puts them, all at rest. */
scp_status scp_world_reset(scp_world* world);

/* One action: actions[dof_count] in [-1, 1] set each DOF's velocity target to a * max_velocity for
 * steps_per_action physics steps. Non-finite or out-of-range values are rejected, never clamped. */
scp_status scp_world_step(scp_world* world, const double* actions, size_t action_count);

/* Flat, self-contained state (layout documented in cpp/src/physics/world_state.cpp). Getting a state also
 * drops the world's contact caches, exactly as setting one does, so that a state determines the future
 * bit for bit: continuing after get_state equals restoring that state anywhere. */
size_t scp_world_state_size(const scp_world* world);
scp_status scp_world_get_state(scp_world* world, uint8_t* buffer, size_t buffer_size);
scp_status scp_world_set_state(scp_world* world, const uint8_t* buffer, size_t buffer_size);

/* Puts the world's robot into the robot part of a state of another model with the same robot fingerprint (the
 * same robot and physics in another scene, e.g. a scene and its control): time, base pose and velocity, joint
 * positions and velocities, drive commands, robot link activation. The world's movable objects go where its
 * scene puts them, at rest. The state is checked as scp_world_set_state checks it, against source_model. */
scp_status scp_world_set_robot_state(scp_world* world, const scp_model* source_model, const uint8_t* buffer,
                                     size_t buffer_size);

typedef struct scp_sampler_options {
    int32_t near_furniture;       /* 1: base placed beside a random piece of furniture, facing it; 0: anywhere
                                     on free floor inside a room; default 1 */
    double min_gap;               /* free space between the base footprint and the furniture, m; default 0.05 */
    double max_gap;               /* default 0.45 */
    double yaw_noise_deg;         /* heading deviation from facing the furniture, uniform +-; default 30 */
    double joint_limit_margin_s;  /* joints start at least margin * max_velocity from each limit (the middle
                                     of the range if it is narrower); default 0.5 */
    double settle_s;              /* simulated seconds with all motors holding before the state is taken;
                                     default 0.5 */
    int32_t max_attempts;         /* collision-free placements tried before giving up; default 5000 */
    int32_t reach;                /* 1: reach starts: the base is placed so that the gripper (the deepest link)
                                     starts reach_min_m to reach_max_m from an object, a fixture or a furniture top
                                     edge; near_furniture and the gaps are then unused; default 0 */
    double reach_min_m;           /* default 0.05 */
    double reach_max_m;           /* default 0.30 */
    int32_t reach_objects_only;   /* 1: reach starts put the gripper near a movable object only (not a fixture or a
                                     furniture top edge); default 0 */
} scp_sampler_options;

/* Fills every field with its default (the values documented above). */
void scp_sampler_options_default(scp_sampler_options* options);
/* Puts the world into a start state drawn from seed (the same seed gives the same state bytes). Its time is 0,
 * or with scheduled elements drawn uniformly in [0, the longest schedule period). */
scp_status scp_world_sample_start(scp_world* world, uint64_t seed, const scp_sampler_options* options);

/* Joint positions and velocities, one per DOF (rad or m). */
scp_status scp_world_get_joint_positions(const scp_world* world, double* out, size_t count);
scp_status scp_world_get_joint_velocities(const scp_world* world, double* out, size_t count);
/* World pose of a body's frame (robot link frame as in the URDF, object frame as in the scene):
 * out[7] = x, y, z, qx, qy, qz, qw. */
scp_status scp_world_get_body_pose(const scp_world* world, int32_t body_id, double* out, size_t count);
/* Poses of all movable objects, out[object_count * 7], layout as scp_world_get_body_pose. */
scp_status scp_world_get_object_poses(const scp_world* world, double* out, size_t count);
/* Body-id pairs (a < b) in contact now, from the last collision pass: out[2 * max_pairs]. */
scp_status scp_world_get_contacts(const scp_world* world, int32_t* out_pairs, size_t max_pairs,
                                  size_t* out_pair_count);
/* The deepest overlap between two bodies now (m, >= 0; 0 when nothing overlaps) and that pair's body ids (a < b;
 * 0 and 0 when nothing overlaps): how far the solver lets a contact penetrate, e.g. under a 100,000 N m drive.
 * include_support 0 leaves out the robot's support (its wheels and casters on the floor), 1 counts it. */
scp_status scp_world_get_deepest_penetration(const scp_world* world, int32_t include_support, double* out_depth,
                                             int32_t* out_body_a, int32_t* out_body_b);
/* The world's simulated time, s (part of its state). */
double scp_world_time(const scp_world* world);

/* What physics steps cost, summed since creation or the last reset (not part of the state): rows and
 * iterations of Bullet's solver and the time of each stage of a step. */
typedef struct scp_physics_counters {
    int64_t steps;
    int64_t island_solves;   /* one per awake island with constraints, per step */
    int64_t iterations;      /* solver iterations, summed over island solves */
    int64_t contact_rows;    /* normal contact rows, summed over island solves */
    int64_t friction_rows;   /* friction rows (two per contact point with friction) */
    int64_t joint_rows;      /* motor and joint-limit rows */
    double collision_s;      /* broadphase and narrowphase */
    double setup_s;          /* solver setup: Jacobians, effective masses, warm start */
    double iterate_s;        /* solver iterations */
    double step_s;           /* whole steps: the above, integration and the engine's own per-step work */
    int64_t solver_fallbacks;  /* direct solver: island solves whose pivoting failed and fell back to sequential
                                  impulse (0 under sequential impulse) */
    int64_t unconverged_solves; /* generalized solver: island solves whose Newton steps reached their limit (50)
                                   before converging; the last iterate is used (0 under the other solvers) */
} scp_physics_counters;

/* The world's physics counters, and their reset to zero. */
scp_status scp_world_get_physics_counters(const scp_world* world, scp_physics_counters* out_counters);
void scp_world_reset_physics_counters(scp_world* world);

/* Holds every DOF still until each acceleration-limited drive (URDF <drive max_acceleration>; under position
 * actions every drive) has reached its commanded position and stopped, at most max_steps physics steps;
 * out_steps (or NULL) gets the steps taken. A model with scheduled elements (scp_model_get_scheduled_bodies)
 * always runs all max_steps, so that every branch from one start ends at the same simulated time. */
scp_status scp_world_settle(scp_world* world, int32_t max_steps, int32_t* out_steps);

/* The contact log: pairs that touched since the log was last cleared (by setting, sampling or resetting a
 * state, or scp_world_clear_contact_log), sorted by body ids. out[max_contacts]; out_count gets the number of
 * pairs, also when it exceeds max_contacts. first_step counts physics steps since the clear. */
scp_status scp_world_get_contact_log(const scp_world* world, scp_contact* out, size_t max_contacts,
                                     size_t* out_count);
scp_status scp_world_clear_contact_log(scp_world* world);
/* out (one per DOF): 1 if that DOF's drive gave its full effort in some physics step since the clear. */
scp_status scp_world_get_effort_saturated(const scp_world* world, uint8_t* out, size_t count);

/* ---------------------------------------------------------------- renderer (off-screen OpenGL) */

typedef struct scp_renderer scp_renderer;

typedef enum scp_gl_backend {
    SCP_GL_AUTO = 0,              /* SCP_GL=egl|osmesa if set, else EGL, then OSMesa */
    SCP_GL_EGL = 1,
    SCP_GL_OSMESA = 2
} scp_gl_backend;

typedef struct scp_renderer_options {
    int32_t width;                /* default 128 */
    int32_t height;               /* default 128 */
    double fov_y_deg;             /* vertical field of view; default 90 */
    double near_clip;             /* default 0.02 m */
    double far_clip;              /* default 50 m */
    scp_gl_backend backend;       /* default SCP_GL_AUTO */
} scp_renderer_options;

typedef struct scp_renderer_info {
    scp_gl_backend backend;       /* the backend that started */
    int32_t width;
    int32_t height;
    char gl_vendor[128];
    char gl_renderer[128];
    char gl_version[128];
} scp_renderer_info;

/* Fills every field with its default (the values documented above). */
void scp_renderer_options_default(scp_renderer_options* options);
/* An off-screen renderer of the model's robot camera with its own GL context (*out_renderer NULL on failure;
 * SCP_ERR_GL when no context can be started). */
scp_status scp_renderer_create(const scp_model* model, const scp_renderer_options* options,
                               scp_renderer** out_renderer);
/* Frees the renderer (NULL: nothing). */
void scp_renderer_free(scp_renderer* renderer);
/* The backend that started, the image size and the GL driver's strings. */
scp_status scp_renderer_get_info(const scp_renderer* renderer, scp_renderer_info* out_info);

/* The robot camera's view of the world. rgb[height * width * 3] uint8, row 0 at the top; body_ids
 * [height * width] int32 (0 = background) or NULL. Sizes are element counts. The world must come from
 * the renderer's model. */
scp_status scp_render(scp_renderer* renderer, const scp_world* world, uint8_t* rgb, size_t rgb_size,
                      int32_t* body_ids, size_t body_ids_size);

/* ---------------------------------------------------------------- pool (batches of SC-experiments) */

/* Worker threads, each with its own world and renderer, running many SC-experiments in one call. The GIL
 * of a Python caller is released for the call (cffi does so). Results are bit-identical whatever the thread
 * count: each experiment depends only on its start state and actions. */
typedef struct scp_pool scp_pool;

typedef struct scp_pool_options {
    int32_t num_threads;              /* 0: one per hardware thread; default 0 */
    scp_renderer_options renderer;    /* every worker's camera; defaults as scp_renderer_options_default */
} scp_pool_options;

/* Experiment i restores start_states[start_index[i]], plays values[i][0..length) on DOF dofs[i] and renders
 * (branch 0); restores again, plays values[i][permutations[i][k]] for k = 0..length and renders (branch 1).
 * Sizes are element counts; optional outputs are NULL with size 0. */
typedef struct scp_batch {
    size_t experiment_count;
    const uint8_t* start_states;      /* [start_count * state_size] */
    size_t start_states_size;         /* bytes in start_states; every *_size counts elements and must equal what
                                         the counts ask for (products checked for overflow) */
    size_t start_count;
    size_t state_size;
    const int32_t* start_index;       /* [experiment_count] */
    size_t start_index_size;
    const int32_t* dofs;              /* [experiment_count] */
    size_t dofs_size;
    int32_t length;                   /* actions per sequence */
    const double* values;             /* [experiment_count * length], each in [-1, 1] */
    size_t values_size;
    const int32_t* permutations;      /* [experiment_count * length], each row a permutation of 0..length-1 */
    size_t permutations_size;
    uint8_t* images;                  /* [experiment_count * 2 * height * width * 3], required */
    size_t images_size;
    int32_t* body_ids;                /* [experiment_count * 2 * height * width] or NULL: each final frame's
                                         per-pixel body id (an instance-segmentation sensor; 0 = nothing) */
    size_t body_ids_size;
    uint8_t* final_states;            /* [experiment_count * 2 * state_size] or NULL */
    size_t final_states_size;
    double* base_poses;               /* [experiment_count * 2 * 7] (x, y, z, qx, qy, qz, qw) or NULL */
    size_t base_poses_size;
    double* object_poses;             /* [experiment_count * 2 * object_count * 7] or NULL */
    size_t object_poses_size;
    double* joint_positions;          /* [experiment_count * 2 * dof_count] or NULL */
    size_t joint_positions_size;
    uint8_t* reached_limit;           /* [experiment_count * 2]: 1 if the acting joint came within 1e-3 of a
                                         limit after some action, or NULL */
    size_t reached_limit_size;
    int32_t settle_steps;             /* after the last action, hold still until every drive that lags (see
                                         scp_world_settle) has reached its commanded position, at most this
                                         many physics steps (with scheduled elements: exactly this many);
                                         0: render at once */
    int32_t contacts_per_branch;      /* capacity per branch of contacts */
    scp_contact* contacts;            /* [experiment_count * 2 * contacts_per_branch] or NULL: the branch's
                                         contact log, sorted by body ids */
    size_t contacts_size;
    int32_t* contact_counts;          /* [experiment_count * 2]: pairs that touched in the branch, also those
                                         beyond the capacity (required with contacts), or NULL */
    size_t contact_counts_size;
    uint8_t* effort_saturated;        /* [experiment_count * 2]: 1 if the acting drive gave its full effort in
                                         some physics step, or NULL */
    size_t effort_saturated_size;
    /* The view during the interaction, for change detection per action (NULL, size 0: not rendered; each
     * costs a render per action). Row k of a branch is after its k-th action as played (branch 1: in the
     * permuted order), before the settle; the last row is therefore not the final image. */
    uint8_t* action_images;           /* [experiment_count * 2 * length * height * width * 3] or NULL */
    size_t action_images_size;
    int32_t* action_body_ids;         /* [experiment_count * 2 * length * height * width] or NULL; needs
                                         action_images */
    size_t action_body_ids_size;
    uint8_t* action_effort_saturated; /* [experiment_count * 2 * length]: 1 if the acting drive gave its full
                                         effort in some physics step of that action (the robot's effort sense),
                                         or NULL */
    size_t action_effort_saturated_size;
    double* action_joint_positions;   /* [experiment_count * 2 * length * dof_count] after each action, or NULL */
    size_t action_joint_positions_size;
} scp_batch;

/* Seconds summed over the worker threads since creation or the last reset. */
typedef struct scp_stage_times {
    double restore_s;
    double physics_s;
    double render_s;
    double readout_s;
    int64_t experiments;
} scp_stage_times;

/* Fills every field with its default (the values documented above). */
void scp_pool_options_default(scp_pool_options* options);
/* The pool's worker threads, each with a world and a renderer of the model (*out_pool NULL on failure). */
scp_status scp_pool_create(const scp_model* model, const scp_pool_options* options, scp_pool** out_pool);
/* Frees the pool (NULL: nothing). */
void scp_pool_free(scp_pool* pool);
/* How many worker threads the pool runs (0 for NULL). */
int32_t scp_pool_thread_count(const scp_pool* pool);
/* Runs every experiment of the batch on the workers and returns when all are done (scp_batch says what each
 * does and writes). */
scp_status scp_pool_run(scp_pool* pool, const scp_batch* batch);
/* out_states[count * state_size]: the start state drawn from each seed, as scp_world_sample_start. */
scp_status scp_pool_sample_starts(scp_pool* pool, const uint64_t* seeds, size_t count,
                                  const scp_sampler_options* options, uint8_t* out_states, size_t out_size);
/* The stage times summed since creation or the last scp_pool_reset_stage_times. */
scp_status scp_pool_get_stage_times(const scp_pool* pool, scp_stage_times* out_times);
/* The workers' physics counters, summed. */
scp_status scp_pool_get_physics_counters(const scp_pool* pool, scp_physics_counters* out_counters);
/* Resets the stage times and the physics counters. */
void scp_pool_reset_stage_times(scp_pool* pool);

/* ---------------------------------------------------------------- environments (reinforcement learning) */

/* N task environments stepped in one call on worker threads (a vector environment), each with its own world:
 * actions in, observations, rewards and end flags out, in caller buffers. An environment whose episode ended is
 * reset by the next step call (gymnasium's next-step auto-reset: that call returns its first observation with
 * reward 0 and no end flag), or with SCP_AUTORESET_SAME_STEP by the step that ended it. Results depend only on
 * each environment's seed and actions, not on threads. */
typedef struct scp_env_batch scp_env_batch;

/* The tasks an environment can run ("reach", "push", ...), index 0 .. scp_task_count() - 1: each one's name (what
 * scp_env_options.task takes) and a one-line description of its goal, reward, success and failure. The strings
 * are static; NULL (and an error message) for an index out of range. */
int32_t scp_task_count(void);
const char* scp_task_name(int32_t index);
const char* scp_task_description(int32_t index);
/* 1 when the task's success is a distance between an achieved and a desired goal, so it runs with the sparse and
 * dense rewards (scp_env_options.reward_type); 0 when not; -1 (and an error message) for an index out of range. */
int32_t scp_task_goal_conditioned(int32_t index);

/* How a task's environments are made by name (the gymnasium ids, scp-bench rl), declared with the task in its C++
 * file, so that no other list names it. */
typedef struct scp_task_info {
    int32_t solver;                   /* an scp_solver_kind: the physics its registered environments step with */
    const char* starts;               /* its episodes' start distribution, a name of scpcore.engine.starts
                                         ("reach", "near_object") */
    double object_max_distance_m;     /* the registered ids' scp_env_options.object_max_distance_m; 0: the
                                         options' default */
    double goal_range_m[2];           /* the registered ids' goal_min_m and goal_max_m; 0 and 0: the options'
                                         defaults */
    const char* id_name;              /* its name in the ids ("Push"); "": its own name, capitalised */
    int32_t id_version;               /* the ids' version */
    const char* id_robots;            /* comma-separated robots its ids are registered for; "": every bundled one */
} scp_task_info;

/* Task index's registration (strings static); SCP_ERR_INVALID_ARGUMENT for an index out of range. */
scp_status scp_task_get_info(int32_t index, scp_task_info* out_info);

typedef enum scp_autoreset {
    SCP_AUTORESET_NEXT_STEP = 0,      /* the step after the end resets (gymnasium's vector default) */
    SCP_AUTORESET_SAME_STEP = 1       /* the ending step resets and returns the new first observation; the last
                                         one goes to scp_env_step.final_observations (stable-baselines3) */
} scp_autoreset;

typedef struct scp_env_options {
    const char* task;                 /* a name from scp_task_name(); default "push" */
    const char* dofs;                 /* comma-separated DOF names the agent acts on, the others hold still;
                                         NULL or "": every DOF */
    int32_t max_steps;                /* actions per episode before truncation; default 50 */
    double goal_min_m;                /* push: goal distance from the object's start; default 0.10 */
    double goal_max_m;                /* default 0.25 */
    double success_radius_m;          /* default 0.05 */
    double object_max_distance_m;     /* the task object lies this close to the gripper at the start; default 0.5 */
    double fall_drop_m;               /* push: the episode ends, failed, when the object drops this far; default 0.1 */
    scp_sampler_options sampler;      /* start states; default reach starts */
    int32_t max_start_draws;          /* start states drawn per reset for one with an object in reach; default 64 */
    int32_t num_threads;              /* 0: one per hardware thread */
    scp_renderer_options renderer;    /* the camera of image observations */
    int32_t images;                   /* 1: reset and step also write each environment's camera image; default 0 */
    scp_autoreset autoreset;          /* default SCP_AUTORESET_NEXT_STEP */
    const char* reward_type;          /* "shaped" (default: the task's own reward; success ends the episode),
                                         "sparse" (0 within success_radius_m of the goal, else -1) or "dense"
                                         (-|achieved - desired|): goal-conditioned (gymnasium-robotics' GoalEnv),
                                         success does not end the episode, the observation holds the two goals */
    int32_t start_bank_size;          /* 0 (default): each episode draws a fresh start. B > 0: episodes start from
                                         B starts, entry j the fresh start of seed start_bank_seed + j, restored
                                         bit for bit; each episode picks one and draws its goal from its own seed */
    uint64_t start_bank_seed;         /* default 0 */
    const double* action_scales;      /* [action_scales_size], one per acting DOF in (0, 1]: an action a on a DOF
                                         commands a * scale of it (the velocity target a * scale * max_velocity,
                                         or under position actions a travel of a * scale * max_velocity * T).
                                         NULL and 0 (default): 1 for every DOF. Copied at creation */
    size_t action_scales_size;
} scp_env_options;

typedef struct scp_env_info {
    size_t env_count;
    size_t observation_size;          /* doubles per environment, positions in the robot base frame: every DOF's
                                         position (cos, sin for a continuous joint), velocity and drive lag (the
                                         commanded position minus the position; 0 where the drive keeps none),
                                         the base's pose in the episode's start frame (x, y, cos yaw, sin yaw) and
                                         velocity (forward, left, yaw rate), the grip point (3); with a task object
                                         (not reach_point) its position (3), quaternion (x, y, z, w), grip point -
                                         object (3), linear and angular velocity (6); then shaped: the goal (3)
                                         and object - goal (or grip point - goal) (3); goal-conditioned: the two
                                         goals */
    size_t action_size;               /* acting DOFs */
    int32_t thread_count;
    int32_t width;                    /* image size (when images) */
    int32_t height;
    size_t goal_size;                 /* goal-conditioned (sparse, dense): 3, else 0. The observation then ends with
                                         the achieved goal and the desired goal, in the episode's start frame */
    size_t achieved_goal_offset;      /* where they start in the observation (0 when goal_size is 0) */
    size_t desired_goal_offset;
} scp_env_info;

/* One step's buffers (element counts; images only when the pool was made with images). */
typedef struct scp_env_step {
    const double* actions;            /* [env_count * action_size], each in [-1, 1] */
    size_t actions_size;
    double* observations;             /* [env_count * observation_size] */
    size_t observations_size;
    double* rewards;                  /* [env_count] */
    size_t rewards_size;
    uint8_t* terminated;              /* [env_count]: success, or the task failed (push: the object fell) */
    size_t terminated_size;
    uint8_t* truncated;               /* [env_count]: max_steps reached */
    size_t truncated_size;
    uint8_t* success;                 /* [env_count] */
    size_t success_size;
    uint8_t* images;                  /* [env_count * height * width * 3] or NULL */
    size_t images_size;
    double* final_observations;       /* same-step auto-reset: [env_count * observation_size], the last observation
                                         of each episode that ended in this step (other rows untouched); else NULL */
    size_t final_observations_size;
} scp_env_step;

/* Fills every field with its default (the values documented above). */
void scp_env_options_default(scp_env_options* options);
/* env_count environments of the task on the model, with their worker threads (*out_pool NULL on failure). */
scp_status scp_env_batch_create(const scp_model* model, const scp_env_options* options, size_t env_count,
                               scp_env_batch** out_pool);
/* Frees the batch and its worlds (NULL: nothing). */
void scp_env_batch_free(scp_env_batch* pool);
/* The batch's counts and buffer sizes. */
scp_status scp_env_batch_get_info(const scp_env_batch* pool, scp_env_info* out_info);
/* New episodes: seeds[env_count] (episode 0 of each), or seeds NULL and seeds_size 0: each environment starts the
 * next episode of its seed, as an auto-reset would; observations[env_count * observation_size]; images as in
 * scp_env_step. */
scp_status scp_env_batch_reset(scp_env_batch* pool, const uint64_t* seeds, size_t seeds_size, double* observations,
                              size_t observations_size, uint8_t* images, size_t images_size);
/* The observation's named parts in order, index 0 .. scp_env_batch_observation_field_count() - 1: "joint_positions",
 * "joint_velocities", "drive_lags", "base_pose", "base_velocity", "grip", then with a task object
 * "object_position", "object_quaternion", "grip_to_object", "object_linear_velocity", "object_angular_velocity",
 * then "goal" and "object_to_goal" or "grip_to_goal" (shaped) or "achieved_goal" and "desired_goal"
 * (goal-conditioned); each with its first double and count (scp_env_info.observation_size). Names are static. */
int32_t scp_env_batch_observation_field_count(const scp_env_batch* pool);
scp_status scp_env_batch_get_observation_field(const scp_env_batch* pool, int32_t index, const char** out_name,
                                              size_t* out_offset, size_t* out_size);
/* Every action is checked before any environment moves. */
scp_status scp_env_batch_step(scp_env_batch* pool, const scp_env_step* step);
/* Draws every start of the pool's start bank not drawn yet, on its threads (otherwise each is drawn when an episode
 * first picks it), so that no later reset pays for one; the environments are left as they are. Refused without a
 * bank. */
scp_status scp_env_batch_draw_start_bank(scp_env_batch* pool);
/* The goal-conditioned reward and success of count pairs of goals (goal_size doubles each; goals_size =
 * count * goal_size), exactly as a step computes them (hindsight relabelling); success may be NULL. Refused for a
 * pool with the shaped reward. */
scp_status scp_env_batch_compute_reward(const scp_env_batch* pool, const double* achieved, const double* desired,
                                       size_t goals_size, size_t count, double* out_rewards, uint8_t* out_success);
/* The environments' physics counters, summed over their worlds (start-bank draws are not counted): with a timer
 * around scp_env_batch_step, step_s tells the physics from the rest of a step (observations, rewards, resets). */
scp_status scp_env_batch_get_physics_counters(const scp_env_batch* pool, scp_physics_counters* out_counters);
void scp_env_batch_reset_physics_counters(scp_env_batch* pool);
/* out_bodies[env_count]: each environment's task object in its current episode (a body id, as scp_model_body_name
 * names it; 0 before the environment's first reset), for scripted controllers and analyses. */
scp_status scp_env_batch_get_task_objects(const scp_env_batch* pool, int32_t* out_bodies, size_t out_size);

#ifdef __cplusplus
}
#endif

#endif /* SCPCORE_SCPCORE_H */
