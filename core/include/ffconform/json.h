// A small strict JSON (RFC 8259) reader whose values remember where they were written.
//
// nlohmann-json gives no line:column per value, and scene errors must name `file:line:col`, so scenes/
// reads JSON itself. Objects keep their members in the order written; a duplicate key is an error.
#pragma once

#include "ffconform/error.h"

#include <string>
#include <string_view>
#include <vector>

namespace ffc::json {

// 1-based line and column (in bytes; a tab counts as one column). {0,0} means "not from a file".
struct Location {
    int line = 0;
    int column = 0;
};

enum class Type { Null, Bool, Number, String, Array, Object };

// "null", "a bool", "a number", "a string", "an array", "an object": for "got ..." in messages.
const char* describe(Type type);

struct Value {
    Type type = Type::Null;
    Location loc;               // where the value's first character is
    bool boolean = false;       // Type::Bool
    double number = 0.0;        // Type::Number: the value as the nearest double
    std::string text;           // Type::Number: the text as written; Type::String: the decoded UTF-8
    std::vector<Value> items;   // Type::Array: the elements; Type::Object: the member values
    std::vector<std::string> keys;      // Type::Object: member keys, parallel to `items`
    std::vector<Location> key_locs;     // Type::Object: where each key's opening quote is

    bool is(Type t) const { return type == t; }
    // Type::Object: the member value for `key`, or nullptr.
    const Value* find(std::string_view key) const;
    Value* find(std::string_view key);
    // Type::Object: removes `key` if present.
    void erase(std::string_view key);

    static Value make_number(double v, Location loc = {});
    static Value make_string(std::string s, Location loc = {});
    static Value make_bool(bool b, Location loc = {});
    static Value make_array(std::vector<Value> items = {}, Location loc = {});
    static Value make_object(Location loc = {});
    // Type::Object: appends a member (the caller keeps keys unique).
    void add(std::string key, Value value);
};

// One component of a key path ("lights[0].spot_cutoff" is lights, [0], spot_cutoff).
struct PathPart {
    std::string key;  // empty for an index
    size_t index = 0;
};
// Parses "a.b[0].c": names of [A-Za-z_][A-Za-z0-9_]*, each followed by any number of [N]; false when it
// is not a key path.
bool parse_key_path(std::string_view text, std::vector<PathPart>& out);
// The first `n` parts as text ("lights[0]").
std::string key_path_text(const std::vector<PathPart>& parts, size_t n);
// Puts `value` at `path` in `root`, creating missing object keys on the way (never array elements; new
// keys get `loc`). Returns "" on success, else why not ("lights[3] does not exist; lights has 1 element
// (array elements are not created)").
std::string put_at_path(Value& root, const std::vector<PathPart>& path, const Value& value, Location loc = {});
// Removes the member at `path`; false when nothing is there.
bool erase_at_path(Value& root, const std::vector<PathPart>& path);

// Nesting deeper than this (arrays and objects) is an error, so hostile input cannot exhaust the stack.
inline constexpr int kMaxDepth = 256;

// Parses one JSON document. Errors read "ORIGIN:LINE:COL: error: what was wrong".
Result<Value> parse(std::string_view text, const std::string& origin);

// Compact text with object keys sorted (byte order) and numbers printed as the shortest text that
// reads back as the same double (std::to_chars). parse(canonical(v)) is equal to v, except locations.
std::string canonical(const Value& value);

// Shortest round-trip text of a double, as canonical() prints it ("45", "0.5", "1e-30").
std::string number_text(double v);

// Two values are equal when they have the same type and content (numbers compare as doubles,
// object members in any order); locations and number spellings are ignored.
bool equal(const Value& a, const Value& b);

} // namespace ffc::json
