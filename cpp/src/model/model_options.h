// The model options, declared once: a table giving each scp_model_options field its kind, default, accepted
// values and how it enters the model's fingerprints. scp_model_options_default, the one validation and the
// fingerprints all read it, so a new option is its header field, one table line and its physics.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "scpcore/scpcore.h"

namespace scp {

class Fnv1a64;

// Which fingerprint an option's value enters.
enum class OptionHash {
    Never,     // it changes what is rendered or measured, not the physics (camera, grip point)
    Contents,  // load_model hashes what it names (the robot and scene files' text, the DOFs' joints)
    Robot,     // the robot fingerprint (and so the model's): robot states move only between equal values
    Scene      // the model fingerprint only (which scene elements, where)
};

// An accepted interval: [minimum, maximum], or (minimum, maximum] when minimum_open.
struct OptionRange {
    double minimum;
    double maximum;
    bool minimum_open;
};

// One scp_model_options field. Built by the helpers in model_options.cpp's table, one line each.
struct ModelOptionField {
    const char* name = "";
    scp_option_kind kind = SCP_OPTION_TEXT;
    std::size_t offset = 0;          // offsetof(scp_model_options, name)
    int32_t length = 1;              // elements of an SCP_OPTION_REALS field
    double default_value = 0.0;      // numbers (every element of a REALS field)
    const char* default_text = nullptr;
    OptionRange range{0.0, 0.0, false};       // REAL, INTEGER; REALS elements before split
    int32_t split = 0;                         // REALS: first element checked against rest_range (length: none)
    OptionRange rest_range{0.0, 0.0, false};
    bool has_sentinel = false;       // one value outside range also accepted: a "let the engine choose"
    double sentinel = 0.0;
    const char* sentinel_name = "";
    const char* enum_type = "";      // CHOICE: the C enumeration's name
    const char* enum_prefix = "";    // CHOICE: what its constants' names begin with ("SCP_SOLVER_")
    std::vector<const char*> choices;  // CHOICE: its constants' names less the prefix, lower case, by value
    const char* unit = "";
    bool required = false;           // TEXT: NULL or "" refused
    OptionHash hash = OptionHash::Never;
    // Options added after results were published hash only where they change the physics from what it was
    // without them, so those results keep their fingerprints: not at their value from before they existed, and
    // only where they apply at all.
    bool hashed_since_start = true;
    double before = 0.0;
    bool (*applies)(const scp_model_options&) = nullptr;  // nullptr: always
    bool hashed_as_tag = false;      // hashed as the text "name=choice" (no bare number that could collide)
    double (*hashed_value)(double) = nullptr;  // REAL: hashed as this of its value (nullptr: as it is)
};

// Every option, in the order the fingerprints hash them (new ones go at the end).
const std::vector<ModelOptionField>& model_option_table();

// Every field at its default.
void fill_model_option_defaults(scp_model_options& options);

// The one check of every field: SCP_ERR_INVALID_ARGUMENT naming the first field out of its accepted values
// ("options.<name>: expected ..., got ...").
void check_model_options(const scp_model_options& options);

// Adds the fields hashed into `which` (Robot or Scene), in the table's order.
void hash_model_options(Fnv1a64& hash, const scp_model_options& options, OptionHash which);

// The options a model is made with: the C struct's fields, its strings owned (copies point at their own).
struct ModelOptions : scp_model_options {
    ModelOptions();  // the table's defaults
    explicit ModelOptions(const scp_model_options& given);
    ModelOptions(const ModelOptions& other);
    ModelOptions& operator=(const ModelOptions& other);

    // Sets a text field to a copy of value (the field then points at this object's copy).
    void set_text(const char* scp_model_options::*field, const std::string& value);
    // The DOFs' joint names from dofs (comma-separated); empty: every non-fixed joint.
    std::vector<std::string> dof_names() const;
    // A text field as a string ("" for NULL).
    static std::string text(const char* value) { return value ? value : ""; }

private:
    void own_texts();
    std::vector<std::string> texts_;  // what the text fields point at, one per TEXT field of the table
};

}  // namespace scp
