// The model option table (model_options.h) and what is made from it: defaults, the validation, the fingerprints.
#include "model/model_options.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/fnv.h"
#include "model/row_constants.h"

namespace scp {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

OptionRange within(double minimum, double maximum) { return {minimum, maximum, false}; }
OptionRange above(double minimum, double maximum) { return {minimum, maximum, true}; }

ModelOptionField field_of(const char* name, scp_option_kind kind, std::size_t offset) {
    ModelOptionField field;
    field.name = name;
    field.kind = kind;
    field.offset = offset;
    return field;
}

// One helper per kind; the modifiers below say how a field is hashed.
ModelOptionField text(const char* name, std::size_t offset, const char* default_text = nullptr) {
    ModelOptionField field = field_of(name, SCP_OPTION_TEXT, offset);
    field.default_text = default_text;
    return field;
}
ModelOptionField real(const char* name, std::size_t offset, double default_value, OptionRange range,
                      const char* unit = "") {
    ModelOptionField field = field_of(name, SCP_OPTION_REAL, offset);
    field.default_value = default_value;
    field.range = range;
    field.unit = unit;
    return field;
}
ModelOptionField integer(const char* name, std::size_t offset, double default_value, OptionRange range) {
    ModelOptionField field = field_of(name, SCP_OPTION_INTEGER, offset);
    field.default_value = default_value;
    field.range = range;
    return field;
}
ModelOptionField seed(const char* name, std::size_t offset) { return field_of(name, SCP_OPTION_SEED, offset); }
ModelOptionField toggle(const char* name, std::size_t offset, bool default_value) {
    ModelOptionField field = field_of(name, SCP_OPTION_SWITCH, offset);
    field.default_value = default_value ? 1.0 : 0.0;
    return field;
}
// names: the constants' names after enum_prefix, lower case, by value.
ModelOptionField choice(const char* name, std::size_t offset, const char* enum_type, const char* enum_prefix,
                        std::vector<const char*> names, int default_value) {
    ModelOptionField field = field_of(name, SCP_OPTION_CHOICE, offset);
    field.enum_type = enum_type;
    field.enum_prefix = enum_prefix;
    field.choices = std::move(names);
    field.default_value = default_value;
    return field;
}
// A fixed-length array whose elements before split lie in range and the rest in rest_range.
ModelOptionField reals(const char* name, std::size_t offset, int32_t length, OptionRange range, int32_t split,
                       OptionRange rest_range, const char* unit) {
    ModelOptionField field = field_of(name, SCP_OPTION_REALS, offset);
    field.length = length;
    field.range = range;
    field.split = split;
    field.rest_range = rest_range;
    field.unit = unit;
    return field;
}

ModelOptionField hashed(ModelOptionField field, OptionHash into) {
    field.hash = into;
    return field;
}
// Hashed only where it is not at `before`, the physics it had before it existed.
ModelOptionField hashed_since(ModelOptionField field, OptionHash into, double before) {
    field.hash = into;
    field.hashed_since_start = false;
    field.before = before;
    return field;
}

ModelOptionField required(ModelOptionField field) {
    field.required = true;
    return field;
}
// Hashed only where applies(options) holds: where the option changes the physics at all.
ModelOptionField only_where(ModelOptionField field, bool (*applies)(const scp_model_options&)) {
    field.applies = applies;
    return field;
}
// Hashed as the text "name=choice": no bare number that could give the bytes of the field hashed before it.
ModelOptionField as_tag(ModelOptionField field) {
    field.hashed_as_tag = true;
    return field;
}
// Hashed as hashed_value(value): an option that restates one from before in other units hashes as the value it
// replaces, where the physics is the same.
ModelOptionField hashed_through(ModelOptionField field, double (*hashed_value)(double)) {
    field.hashed_value = hashed_value;
    return field;
}
// One value outside the range also accepted, named in the message.
ModelOptionField or_sentinel(ModelOptionField field, double sentinel, const char* sentinel_name) {
    field.has_sentinel = true;
    field.sentinel = sentinel;
    field.sentinel_name = sentinel_name;
    return field;
}

bool generalized_solver(const scp_model_options& options) { return options.solver == SCP_SOLVER_GENERALIZED; }
bool not_generalized_solver(const scp_model_options& options) { return options.solver != SCP_SOLVER_GENERALIZED; }
// Until 0.22 every row was stated per step, and its physics changed with the step; since, a stiffness and a time
// constant fix it. The two agree at the reference step with the default time constant, and only there.
bool rows_differ_from_per_step(const scp_model_options& options) {
    return options.physics_dt != kReferenceStep || options.constraint_time_constant != kDefaultConstraintTimeConstant;
}
// The constraint force mixing a stiffness gave at the reference step: what friction_cfm and contact_cfm held.
double mixing_at_reference_step(double stiffness) {
    return constraint_mixing(stiffness, kReferenceStep, kDefaultConstraintTimeConstant);
}

#define SCP_FIELD(name) #name, offsetof(scp_model_options, name)

std::vector<ModelOptionField> make_table() {
    const std::vector<const char*> solvers{"sequential_impulse", "direct", "generalized"};
    return {
        required(hashed(text(SCP_FIELD(robot_path)), OptionHash::Contents)),
        hashed(text(SCP_FIELD(dofs)), OptionHash::Contents),
        hashed(real(SCP_FIELD(physics_dt), 1.0 / 240.0, above(0.0, 0.1), "s"), OptionHash::Robot),
        hashed(integer(SCP_FIELD(steps_per_action), 24, within(1, 100000)), OptionHash::Robot),
        hashed(integer(SCP_FIELD(solver_iterations), 50, within(1, 10000)), OptionHash::Robot),
        hashed(real(SCP_FIELD(solver_residual), 1e-7, within(0.0, kInfinity)), OptionHash::Robot),
        hashed(real(SCP_FIELD(solver_warm_start), 1.0, within(0.0, 1.0)), OptionHash::Robot),
        hashed(integer(SCP_FIELD(solver_motor_sweeps), 1, within(1, 1000)), OptionHash::Robot),
        // Stated per step as friction_cfm (1e-5 by default) until 0.22, and hashed as that value.
        hashed_through(hashed(real(SCP_FIELD(friction_stiffness), 4.8e6, within(0.0, kInfinity), "N/m"),
                              OptionHash::Robot),
                       mixing_at_reference_step),
        hashed_since(choice(SCP_FIELD(solver), "scp_solver_kind", "SCP_SOLVER_", solvers,
                            SCP_SOLVER_SEQUENTIAL_IMPULSE),
                     OptionHash::Robot, SCP_SOLVER_SEQUENTIAL_IMPULSE),
        // Softness exists only in the generalized solver, which had it from its first release.
        only_where(hashed(real(SCP_FIELD(generalized_softness), 1e-3, within(1e-12, 1.0)), OptionHash::Robot),
                   generalized_solver),
        // A box is what the generalized solver always does; it changes sequential impulse, and the direct
        // solver's fallback to it.
        as_tag(only_where(hashed_since(choice(SCP_FIELD(friction_shape), "scp_friction_shape", "SCP_FRICTION_",
                                              {"solver_default", "box"}, SCP_FRICTION_SOLVER_DEFAULT),
                                       OptionHash::Robot, SCP_FRICTION_SOLVER_DEFAULT),
                          not_generalized_solver)),
        // Hashed as resolved (load_model): the solver's default is rigid under sequential impulse, as before it
        // existed. Stated per step as contact_cfm until 0.22, and hashed as that value.
        or_sentinel(hashed_through(hashed_since(real(SCP_FIELD(contact_stiffness), SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT,
                                                     within(0.0, kInfinity), "N/m"),
                                                OptionHash::Robot, SCP_STIFFNESS_RIGID),
                                   mixing_at_reference_step),
                    SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT, "SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT"),
        hashed(real(SCP_FIELD(gravity), 9.81, within(0.0, kInfinity), "m/s^2"), OptionHash::Robot),
        hashed(real(SCP_FIELD(motor_effort_scale), 1.0, above(0.0, kInfinity)), OptionHash::Robot),
        hashed(toggle(SCP_FIELD(self_collision), true), OptionHash::Robot),
        hashed(toggle(SCP_FIELD(fixed_base), false), OptionHash::Robot),
        hashed(reals(SCP_FIELD(base_pose), 4, within(-1e4, 1e4), 3, within(-100.0, 100.0), "m, m, m, rad"),
               OptionHash::Robot),
        hashed(choice(SCP_FIELD(action_interface), "scp_action_interface", "SCP_ACTIONS_", {"velocity", "position"},
                      SCP_ACTIONS_VELOCITY),
               OptionHash::Robot),
        // The drive description's text is hashed with it (load_model), where a profile reads one.
        hashed_since(choice(SCP_FIELD(drives), "scp_drive_profile", "SCP_DRIVES_", {"urdf", "paper", "real"},
                            SCP_DRIVES_URDF),
                     OptionHash::Robot, SCP_DRIVES_URDF),
        hashed(text(SCP_FIELD(scene_path)), OptionHash::Contents),
        hashed(seed(SCP_FIELD(scene_seed)), OptionHash::Scene),
        hashed(choice(SCP_FIELD(scene_content), "scp_scene_content", "SCP_SCENE_", {"all", "static", "floor"},
                      SCP_SCENE_ALL),
               OptionHash::Scene),
        text(SCP_FIELD(camera_link), "eyes"),
        reals(SCP_FIELD(camera_offset), 6, within(-100.0, 100.0), 3, within(-10.0, 10.0), "m, m, m, rad, rad, rad"),
        text(SCP_FIELD(grip_link)),
        reals(SCP_FIELD(grip_offset), 3, within(-kInfinity, kInfinity), 3, within(0.0, 0.0), "m"),
        // Hashed wherever the rows are not what their per-step statement was (another step or time constant).
        only_where(hashed(real(SCP_FIELD(constraint_time_constant), kDefaultConstraintTimeConstant,
                               above(0.0, 1.0), "s"),
                          OptionHash::Robot),
                   rows_differ_from_per_step),
    };
}

#undef SCP_FIELD

template <typename T>
T& at(scp_model_options& options, const ModelOptionField& field) {
    return *reinterpret_cast<T*>(reinterpret_cast<char*>(&options) + field.offset);
}
template <typename T>
const T& at(const scp_model_options& options, const ModelOptionField& field) {
    return *reinterpret_cast<const T*>(reinterpret_cast<const char*>(&options) + field.offset);
}

std::string number_text(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

std::string range_text(const OptionRange& range) {
    if (range.minimum == -kInfinity && range.maximum == kInfinity) return "a finite number";
    if (range.maximum == kInfinity)
        return std::string("a finite number ") + (range.minimum_open ? "> " : ">= ") + number_text(range.minimum);
    return std::string("a number in ") + (range.minimum_open ? "(" : "[") + number_text(range.minimum) + ", " +
           number_text(range.maximum) + "]";
}

bool in_range(double value, const OptionRange& range) {
    if (!std::isfinite(value)) return false;
    return (range.minimum_open ? value > range.minimum : value >= range.minimum) && value <= range.maximum;
}

[[noreturn]] void refuse(const std::string& name, const std::string& expected, const std::string& got) {
    fail(SCP_ERR_INVALID_ARGUMENT, "options." + name + ": expected " + expected + ", got " + got);
}

std::string unit_text(const ModelOptionField& field) {
    return *field.unit ? std::string(" (") + field.unit + ")" : std::string();
}

void check_field(const scp_model_options& options, const ModelOptionField& field) {
    switch (field.kind) {
        case SCP_OPTION_TEXT: {
            const char* value = at<const char*>(options, field);
            if (field.required && (!value || !*value)) refuse(field.name, "a file path (it is required)", "none");
            return;
        }
        case SCP_OPTION_REAL: {
            const double value = at<double>(options, field);
            if (field.has_sentinel && value == field.sentinel) return;
            if (!in_range(value, field.range))
                refuse(field.name,
                       range_text(field.range) + unit_text(field) +
                           (field.has_sentinel ? std::string(", or ") + number_text(field.sentinel) + " (" +
                                                     field.sentinel_name + ")"
                                               : std::string()),
                       number_text(value));
            return;
        }
        case SCP_OPTION_INTEGER: {
            const int32_t value = at<int32_t>(options, field);
            if (!in_range(value, field.range))
                refuse(field.name, "an integer in [" + number_text(field.range.minimum) + ", " +
                                       number_text(field.range.maximum) + "]",
                       std::to_string(value));
            return;
        }
        case SCP_OPTION_SEED: return;  // every 64-bit value is a seed
        case SCP_OPTION_SWITCH: {
            const int32_t value = at<int32_t>(options, field);
            if (value != 0 && value != 1) refuse(field.name, "0 or 1", std::to_string(value));
            return;
        }
        case SCP_OPTION_CHOICE: {
            const int32_t value = at<int32_t>(options, field);
            if (value < 0 || value >= static_cast<int32_t>(field.choices.size())) {
                std::string expected;
                for (size_t i = 0; i < field.choices.size(); ++i) {
                    std::string constant = std::string(field.enum_prefix) + field.choices[i];
                    for (char& c : constant) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
                    expected += (i ? (i + 1 == field.choices.size() ? " or " : ", ") : "") + constant + " (" +
                                std::to_string(i) + ")";
                }
                expected += std::string(" (an ") + field.enum_type + ")";
                refuse(field.name, expected, std::to_string(value));
            }
            return;
        }
        case SCP_OPTION_REALS: {
            const double* values = &at<double>(options, field);
            for (int32_t i = 0; i < field.length; ++i) {
                const OptionRange& range = i < field.split ? field.range : field.rest_range;
                if (!in_range(values[i], range))
                    refuse(std::string(field.name) + "[" + std::to_string(i) + "]",
                           range_text(range) + unit_text(field), number_text(values[i]));
            }
            return;
        }
    }
    fail(SCP_ERR_INTERNAL, std::string("option table: unknown kind of ") + field.name);
}

double numeric_value(const scp_model_options& options, const ModelOptionField& field) {
    switch (field.kind) {
        case SCP_OPTION_REAL: return at<double>(options, field);
        case SCP_OPTION_INTEGER:
        case SCP_OPTION_SWITCH:
        case SCP_OPTION_CHOICE: return at<int32_t>(options, field);
        case SCP_OPTION_SEED: return static_cast<double>(at<uint64_t>(options, field));
        default: fail(SCP_ERR_INTERNAL, std::string("option table: ") + field.name + " has no single number");
    }
}

// The bytes each kind has always been hashed as: a switch as one byte (it was a C++ bool), the others as stored.
void hash_field(Fnv1a64& hash, const scp_model_options& options, const ModelOptionField& field) {
    if (field.hashed_as_tag) {
        hash.add(std::string(field.name) + "=" + field.choices.at(at<int32_t>(options, field)));
        return;
    }
    switch (field.kind) {
        case SCP_OPTION_REAL: {
            const double value = at<double>(options, field);
            hash.add_value(field.hashed_value ? field.hashed_value(value) : value);
            return;
        }
        case SCP_OPTION_INTEGER:
        case SCP_OPTION_CHOICE: hash.add_value(at<int32_t>(options, field)); return;
        case SCP_OPTION_SEED: hash.add_value(at<uint64_t>(options, field)); return;
        case SCP_OPTION_SWITCH: hash.add_value(static_cast<bool>(at<int32_t>(options, field))); return;
        case SCP_OPTION_REALS:
            for (int32_t i = 0; i < field.length; ++i) hash.add_value((&at<double>(options, field))[i]);
            return;
        case SCP_OPTION_TEXT: break;
    }
    fail(SCP_ERR_INTERNAL, std::string("option table: ") + field.name + " cannot be hashed by value");
}

}  // namespace

const std::vector<ModelOptionField>& model_option_table() {
    static const std::vector<ModelOptionField> table = make_table();
    return table;
}

void fill_model_option_defaults(scp_model_options& options) {
    std::memset(&options, 0, sizeof options);
    for (const ModelOptionField& field : model_option_table()) {
        switch (field.kind) {
            case SCP_OPTION_TEXT: at<const char*>(options, field) = field.default_text; break;
            case SCP_OPTION_REAL: at<double>(options, field) = field.default_value; break;
            case SCP_OPTION_INTEGER:
            case SCP_OPTION_SWITCH:
            case SCP_OPTION_CHOICE: at<int32_t>(options, field) = static_cast<int32_t>(field.default_value); break;
            case SCP_OPTION_SEED: at<uint64_t>(options, field) = 0; break;
            case SCP_OPTION_REALS:
                for (int32_t i = 0; i < field.length; ++i) (&at<double>(options, field))[i] = field.default_value;
                break;
        }
    }
}

void check_model_options(const scp_model_options& options) {
    for (const ModelOptionField& field : model_option_table()) check_field(options, field);
}

void hash_model_options(Fnv1a64& hash, const scp_model_options& options, OptionHash which) {
    for (const ModelOptionField& field : model_option_table()) {
        if (field.hash != which) continue;
        if (field.applies && !field.applies(options)) continue;
        if (!field.hashed_since_start && numeric_value(options, field) == field.before) continue;
        hash_field(hash, options, field);
    }
}

ModelOptions::ModelOptions() : scp_model_options() { fill_model_option_defaults(*this); }

ModelOptions::ModelOptions(const scp_model_options& given) : scp_model_options(given) { own_texts(); }

ModelOptions::ModelOptions(const ModelOptions& other) : scp_model_options(other) { own_texts(); }

ModelOptions& ModelOptions::operator=(const ModelOptions& other) {
    if (this != &other) {
        static_cast<scp_model_options&>(*this) = other;
        own_texts();
    }
    return *this;
}

void ModelOptions::own_texts() {
    std::vector<std::string> copies;
    for (const ModelOptionField& field : model_option_table())
        if (field.kind == SCP_OPTION_TEXT) copies.push_back(text(at<const char*>(*this, field)));
    texts_ = std::move(copies);  // every pointer is re-aimed below, after the last move of the strings
    size_t index = 0;
    for (const ModelOptionField& field : model_option_table()) {
        if (field.kind != SCP_OPTION_TEXT) continue;
        const char*& value = at<const char*>(*this, field);
        if (value) value = texts_[index].c_str();
        ++index;
    }
}

void ModelOptions::set_text(const char* scp_model_options::*field, const std::string& value) {
    const std::string kept = value;  // value may be one of texts_
    this->*field = kept.c_str();
    own_texts();
}

std::vector<std::string> ModelOptions::dof_names() const {
    std::vector<std::string> names;
    std::stringstream stream(text(dofs));
    std::string name;
    while (std::getline(stream, name, ',')) {
        const size_t first = name.find_first_not_of(" \t");
        const size_t last = name.find_last_not_of(" \t");
        if (first == std::string::npos) continue;
        names.push_back(name.substr(first, last - first + 1));
    }
    return names;
}

}  // namespace scp
