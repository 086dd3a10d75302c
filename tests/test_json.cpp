// The scene JSON reader: strict RFC 8259, locations, canonical text.
#include "ffconform/json.h"

#include <catch2/catch.hpp>

#include <string>
#include <tuple>

using ffc::json::canonical;
using ffc::json::parse;
using ffc::json::Type;

namespace {
std::string error_of(const std::string& text) {
    auto r = parse(text, "t.json");
    return r ? std::string("ok") : r.error().message;
}
} // namespace

TEST_CASE("Valid documents round-trip through canonical text", "[json]") {
    auto [text, expected] = GENERATE(table<std::string, std::string>({
        {"null", "null"},
        {" true ", "true"},
        {"false", "false"},
        {"0", "0"},
        {"-0", "-0"},
        {"45", "45"},
        {"45.0", "45"},
        {"0.5", "0.5"},
        {"1e-30", "1e-30"},
        {"1E+2", "100"},
        {"0.1", "0.1"},
        {"123456789012345678", "123456789012345680"},
        {"1e-310", "1e-310"},
        {"1e-400", "0"},
        {"\"a\\u00e9\\n\\\"\\\\\\/\\t\"", "\"a\xc3\xa9\\n\\\"\\\\/\\t\""},
        {"\"\\ud83d\\ude00\"", "\"\xf0\x9f\x98\x80\""},
        {"\"\\u0001\"", "\"\\u0001\""},
        {"[ 1 , [ ] , { } ]", "[1,[],{}]"},
        {"{\"b\": 1, \"a\": [true, null], \"c\": {\"z\": 0, \"y\": \"s\"}}",
         "{\"a\":[true,null],\"b\":1,\"c\":{\"y\":\"s\",\"z\":0}}"},
    }));
    CAPTURE(text);
    auto v = parse(text, "t.json");
    REQUIRE(v.ok());
    const std::string c = canonical(*v);
    CHECK(c == expected);
    auto again = parse(c, "t.json");
    REQUIRE(again.ok());
    CHECK(ffc::json::equal(*v, *again));
    CHECK(canonical(*again) == c);
}

TEST_CASE("Every syntax error names its line and column word for word", "[json]") {
    auto [text, expected] = GENERATE(table<std::string, std::string>({
        {"", "t.json:1:1: error: unexpected end of input; expected a value"},
        {"  \n  ", "t.json:2:3: error: unexpected end of input; expected a value"},
        {"{\"a\": 1,}", "t.json:1:9: error: trailing ',' before '}' is not allowed in JSON; expected a string key"},
        {"[1, 2,]", "t.json:1:7: error: trailing ',' before ']' is not allowed in JSON; expected a value"},
        {"{\"a\": 1 \"b\": 2}", "t.json:1:9: error: expected ',' or '}' after object member, got '\"'"},
        {"[1 2]", "t.json:1:4: error: expected ',' or ']' after array element, got '2'"},
        {"{\"a\" 1}", "t.json:1:6: error: expected ':' after object key, got '1'"},
        {"{a: 1}", "t.json:1:2: error: expected a string key, got 'a'"},
        {"{\"a\": 1", "t.json:1:8: error: unexpected end of input; expected ',' or '}' after object member"},
        {"[1", "t.json:1:3: error: unexpected end of input; expected ',' or ']' after array element"},
        {"{\n  \"a\": 1,\n  \"a\": 2\n}", "t.json:3:3: error: duplicate key \"a\"; it was first given at 2:3"},
        {"// c\n1", "t.json:1:1: error: unexpected '/'; expected a value"},
        {"[1] x", "t.json:1:5: error: unexpected 'x' after the JSON value; expected end of input"},
        {"tru", "t.json:1:1: error: invalid literal \"tru\"; expected true, false or null"},
        {"nul", "t.json:1:1: error: invalid literal \"nul\"; expected true, false or null"},
        {"[01]", "t.json:1:2: error: invalid number \"01\"; expected a JSON number like 0, -1.5 or 2e-3"},
        {"[1.]", "t.json:1:2: error: invalid number \"1.\"; expected a JSON number like 0, -1.5 or 2e-3"},
        {"-", "t.json:1:1: error: invalid number \"-\"; expected a JSON number like 0, -1.5 or 2e-3"},
        {"[.5]", "t.json:1:2: error: unexpected '.'; expected a value"},
        {"1e999", "t.json:1:1: error: number 1e999 is out of range for a double"},
        {"\"abc", "t.json:1:1: error: unterminated string; expected a closing '\"'"},
        {"\"a\tb\"", "t.json:1:3: error: control character U+0009 in string; write it as an escape such as \\n or \\u0009"},
        {"\"\\q\"", "t.json:1:2: error: invalid escape '\\q' in string; expected one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX"},
        {"\"\\u12g4\"", "t.json:1:2: error: invalid \\u escape in string; expected 4 hex digits"},
        {"\"\\ud800x\"", "t.json:1:2: error: unpaired surrogate in \\u escape; expected a low surrogate \\uDC00..\\uDFFF to follow"},
        {"\"\\udc00\"", "t.json:1:2: error: unpaired surrogate in \\u escape; a low surrogate must follow a high one"},
        {"\"\xff\"", "t.json:1:2: error: invalid UTF-8 byte 0xFF in string"},
        {"\"\xc0\xaf\"", "t.json:1:2: error: invalid UTF-8 byte 0xC0 in string"},
        {"\xef\xbb\xbf{}", "t.json:1:1: error: unexpected byte 0xEF; expected a value"},
    }));
    CAPTURE(text);
    CHECK(error_of(text) == expected);
}

TEST_CASE("Values and keys carry the line and column of their first character", "[json]") {
    auto v = parse("{\n  \"size\": [64,\n    32],\n\t\"n\": null\n}", "t.json");
    REQUIRE(v.ok());
    CHECK(v->loc.line == 1);
    CHECK(v->loc.column == 1);
    REQUIRE(v->keys.size() == 2);
    CHECK(v->key_locs[0].line == 2);
    CHECK(v->key_locs[0].column == 3);
    const auto& size = v->items[0];
    CHECK(size.loc.line == 2);
    CHECK(size.loc.column == 11);
    CHECK(size.items[1].loc.line == 3);
    CHECK(size.items[1].loc.column == 5);
    CHECK(size.items[1].text == "32");
    CHECK(v->key_locs[1].column == 2);  // a tab is one column
    CHECK(v->items[1].is(Type::Null));
}

TEST_CASE("Numbers keep their written text and their double value", "[json]") {
    auto v = parse("[1.50, -2E3, 0.1]", "t.json");
    REQUIRE(v.ok());
    CHECK(v->items[0].text == "1.50");
    CHECK(v->items[0].number == 1.5);
    CHECK(v->items[1].text == "-2E3");
    CHECK(v->items[1].number == -2000.0);
    CHECK(v->items[2].number == 0.1);
}

TEST_CASE("Nesting is limited to 256 levels so hostile input cannot exhaust the stack", "[json]") {
    const int depth = ffc::json::kMaxDepth;
    CHECK(error_of(std::string(static_cast<size_t>(depth), '[') + std::string(static_cast<size_t>(depth), ']')) == "ok");
    CHECK(error_of(std::string(static_cast<size_t>(depth + 1), '[') + std::string(static_cast<size_t>(depth + 1), ']')) ==
          "t.json:1:257: error: nesting deeper than 256 levels of arrays and objects");
    std::string objects;
    for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
    CHECK(error_of(objects) == "t.json:1:1281: error: nesting deeper than 256 levels of arrays and objects");
}

TEST_CASE("Duplicate keys are an error even when nested", "[json]") {
    CHECK(error_of("{\"a\": {\"x\": 1, \"y\": 2, \"x\": 3}}") ==
          "t.json:1:24: error: duplicate key \"x\"; it was first given at 1:8");
    CHECK(error_of("[{\"x\": 1}, {\"x\": 1}]") == "ok");
}

TEST_CASE("Canonical text sorts keys by byte order and escapes control characters", "[json]") {
    auto v = parse("{\"b\":1,\"B\":2,\"a\\u001f\":3,\"\":4}", "t.json");
    REQUIRE(v.ok());
    CHECK(canonical(*v) == "{\"\":4,\"B\":2,\"a\\u001F\":3,\"b\":1}");
}
