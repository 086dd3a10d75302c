#include "ffconform/json.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <numeric>
#include <system_error>

namespace ffc::json {

const char* describe(Type type) {
    switch (type) {
    case Type::Null: return "null";
    case Type::Bool: return "a bool";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
    }
    return "?";
}

const Value* Value::find(std::string_view key) const {
    for (size_t i = 0; i < keys.size(); ++i)
        if (keys[i] == key) return &items[i];
    return nullptr;
}

Value* Value::find(std::string_view key) {
    return const_cast<Value*>(static_cast<const Value*>(this)->find(key));
}

void Value::erase(std::string_view key) {
    for (size_t i = 0; i < keys.size(); ++i) {
        if (keys[i] == key) {
            keys.erase(keys.begin() + static_cast<std::ptrdiff_t>(i));
            key_locs.erase(key_locs.begin() + static_cast<std::ptrdiff_t>(i));
            items.erase(items.begin() + static_cast<std::ptrdiff_t>(i));
            return;
        }
    }
}

Value Value::make_number(double v, Location loc) {
    Value out;
    out.type = Type::Number;
    out.number = v;
    out.text = number_text(v);
    out.loc = loc;
    return out;
}

Value Value::make_string(std::string s, Location loc) {
    Value out;
    out.type = Type::String;
    out.text = std::move(s);
    out.loc = loc;
    return out;
}

Value Value::make_bool(bool b, Location loc) {
    Value out;
    out.type = Type::Bool;
    out.boolean = b;
    out.loc = loc;
    return out;
}

Value Value::make_array(std::vector<Value> items, Location loc) {
    Value out;
    out.type = Type::Array;
    out.items = std::move(items);
    out.loc = loc;
    return out;
}

void Value::add(std::string key, Value value) {
    keys.push_back(std::move(key));
    key_locs.push_back(value.loc);
    items.push_back(std::move(value));
}

Value Value::make_object(Location loc) {
    Value out;
    out.type = Type::Object;
    out.loc = loc;
    return out;
}

namespace {

std::string char_text(unsigned char c) {
    char buf[16];
    if (c >= 0x20 && c < 0x7f) std::snprintf(buf, sizeof buf, "'%c'", c);
    else std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
    return buf;
}

class Parser {
  public:
    Parser(std::string_view text, const std::string& origin) : s_(text), origin_(origin) {}

    Result<Value> run() {
        skip_ws();
        Value v;
        if (!parse_value(v, 0)) return Error{err_};
        skip_ws();
        if (pos_ < s_.size()) {
            fail(here(), "unexpected " + char_text(static_cast<unsigned char>(s_[pos_])) +
                             " after the JSON value; expected end of input");
            return Error{err_};
        }
        return v;
    }

  private:
    std::string_view s_;
    const std::string& origin_;
    size_t pos_ = 0;
    int line_ = 1;
    size_t line_start_ = 0;
    std::string err_;

    Location here() const { return {line_, static_cast<int>(pos_ - line_start_) + 1}; }

    bool fail(Location loc, const std::string& what) {
        err_ = origin_ + ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column) + ": error: " + what;
        return false;
    }

    void skip_ws() {
        while (pos_ < s_.size()) {
            char c = s_[pos_];
            if (c == '\n') {
                ++pos_;
                ++line_;
                line_start_ = pos_;
            } else if (c == ' ' || c == '\t' || c == '\r') {
                ++pos_;
            } else {
                break;
            }
        }
    }

    bool at_end() const { return pos_ >= s_.size(); }

    bool parse_value(Value& out, int depth) {
        if (at_end()) return fail(here(), "unexpected end of input; expected a value");
        out.loc = here();
        char c = s_[pos_];
        switch (c) {
        case '{': return parse_object(out, depth + 1);
        case '[': return parse_array(out, depth + 1);
        case '"': out.type = Type::String; return parse_string(out.text);
        case 't': return parse_literal(out, "true", Type::Bool, true);
        case 'f': return parse_literal(out, "false", Type::Bool, false);
        case 'n': return parse_literal(out, "null", Type::Null, false);
        default:
            if (c == '-' || (c >= '0' && c <= '9')) return parse_number(out);
            return fail(here(), "unexpected " + char_text(static_cast<unsigned char>(c)) + "; expected a value");
        }
    }

    bool parse_literal(Value& out, std::string_view word, Type type, bool b) {
        if (s_.substr(pos_, word.size()) != word) {
            size_t end = pos_;
            while (end < s_.size() && std::isalnum(static_cast<unsigned char>(s_[end])) && end - pos_ < 32) ++end;
            return fail(here(), "invalid literal \"" + std::string(s_.substr(pos_, end - pos_)) +
                                    "\"; expected true, false or null");
        }
        pos_ += word.size();
        out.type = type;
        out.boolean = b;
        return true;
    }

    bool parse_number(Value& out) {
        Location start = here();
        size_t p = pos_;
        auto digit = [&](size_t i) { return i < s_.size() && s_[i] >= '0' && s_[i] <= '9'; };
        bool good = true;
        if (p < s_.size() && s_[p] == '-') ++p;
        if (!digit(p)) {
            good = false;
        } else if (s_[p] == '0') {
            ++p;
            if (digit(p)) good = false; // leading zero
        } else {
            while (digit(p)) ++p;
        }
        if (good && p < s_.size() && s_[p] == '.') {
            ++p;
            if (!digit(p)) good = false;
            while (digit(p)) ++p;
        }
        if (good && p < s_.size() && (s_[p] == 'e' || s_[p] == 'E')) {
            ++p;
            if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
            if (!digit(p)) good = false;
            while (digit(p)) ++p;
        }
        if (!good) {
            // Show the whole malformed token, up to a delimiter.
            size_t end = pos_;
            while (end < s_.size() && end - pos_ < 32 &&
                   (std::isalnum(static_cast<unsigned char>(s_[end])) || s_[end] == '.' || s_[end] == '-' ||
                    s_[end] == '+'))
                ++end;
            return fail(start, "invalid number \"" + std::string(s_.substr(pos_, end - pos_)) +
                                   "\"; expected a JSON number like 0, -1.5 or 2e-3");
        }
        out.type = Type::Number;
        out.text = std::string(s_.substr(pos_, p - pos_));
        auto [ptr, ec] = std::from_chars(s_.data() + pos_, s_.data() + p, out.number);
        if (ec == std::errc::result_out_of_range) {
            // from_chars also reports underflow (denormals, 1e-400) as out of range; strtod gives the
            // nearest double there (the text is a valid JSON number, which strtod reads in the C locale).
            double v = std::strtod(out.text.c_str(), nullptr);
            if (std::isinf(v)) return fail(start, "number " + out.text + " is out of range for a double");
            out.number = v;
        } else if (ec != std::errc() || ptr != s_.data() + p) {
            return fail(start, "invalid number \"" + out.text + "\"");
        }
        pos_ = p;
        return true;
    }

    static void append_utf8(std::string& out, unsigned cp) {
        if (cp < 0x80) {
            out += static_cast<char>(cp);
        } else if (cp < 0x800) {
            out += static_cast<char>(0xC0 | (cp >> 6));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            out += static_cast<char>(0xE0 | (cp >> 12));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        } else {
            out += static_cast<char>(0xF0 | (cp >> 18));
            out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
            out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (cp & 0x3F));
        }
    }

    bool read_hex4(unsigned& cp) {
        Location loc = here();
        cp = 0;
        for (int i = 0; i < 4; ++i) {
            size_t p = pos_ + 2 + static_cast<size_t>(i);
            char c = p < s_.size() ? s_[p] : '\0';
            unsigned d;
            if (c >= '0' && c <= '9') d = static_cast<unsigned>(c - '0');
            else if (c >= 'a' && c <= 'f') d = static_cast<unsigned>(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') d = static_cast<unsigned>(c - 'A' + 10);
            else return fail(loc, "invalid \\u escape in string; expected 4 hex digits");
            cp = cp * 16 + d;
        }
        pos_ += 6;
        return true;
    }

    // Length of a valid UTF-8 sequence starting at pos_, or 0.
    size_t utf8_length() const {
        auto byte = [&](size_t i) -> unsigned { return i < s_.size() ? static_cast<unsigned char>(s_[i]) : 0u; };
        unsigned c = byte(pos_);
        auto cont = [&](size_t i) { return (byte(pos_ + i) & 0xC0) == 0x80; };
        if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
        if (c >= 0xE0 && c <= 0xEF) {
            unsigned c1 = byte(pos_ + 1);
            if (c == 0xE0 && c1 < 0xA0) return 0;  // overlong
            if (c == 0xED && c1 > 0x9F) return 0;  // surrogates
            return cont(1) && cont(2) ? 3 : 0;
        }
        if (c >= 0xF0 && c <= 0xF4) {
            unsigned c1 = byte(pos_ + 1);
            if (c == 0xF0 && c1 < 0x90) return 0;
            if (c == 0xF4 && c1 > 0x8F) return 0;
            return cont(1) && cont(2) && cont(3) ? 4 : 0;
        }
        return 0;
    }

    bool parse_string(std::string& out) {
        Location start = here();
        ++pos_; // opening quote
        out.clear();
        while (true) {
            if (at_end()) return fail(start, "unterminated string; expected a closing '\"'");
            unsigned char c = static_cast<unsigned char>(s_[pos_]);
            if (c == '"') {
                ++pos_;
                return true;
            }
            if (c < 0x20) {
                char buf[96];
                std::snprintf(buf, sizeof buf,
                              "control character U+%04X in string; write it as an escape such as \\n or \\u%04X", c, c);
                return fail(here(), buf);
            }
            if (c == '\\') {
                char e = pos_ + 1 < s_.size() ? s_[pos_ + 1] : '\0';
                switch (e) {
                case '"': out += '"'; pos_ += 2; break;
                case '\\': out += '\\'; pos_ += 2; break;
                case '/': out += '/'; pos_ += 2; break;
                case 'b': out += '\b'; pos_ += 2; break;
                case 'f': out += '\f'; pos_ += 2; break;
                case 'n': out += '\n'; pos_ += 2; break;
                case 'r': out += '\r'; pos_ += 2; break;
                case 't': out += '\t'; pos_ += 2; break;
                case 'u': {
                    Location loc = here();
                    unsigned cp;
                    if (!read_hex4(cp)) return false;
                    if (cp >= 0xD800 && cp <= 0xDBFF) {
                        unsigned lo = 0;
                        if (s_.substr(pos_, 2) != "\\u" || !read_hex4(lo) || lo < 0xDC00 || lo > 0xDFFF)
                            return fail(loc, "unpaired surrogate in \\u escape; expected a low surrogate \\uDC00..\\uDFFF to follow");
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                    } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                        return fail(loc, "unpaired surrogate in \\u escape; a low surrogate must follow a high one");
                    }
                    append_utf8(out, cp);
                    break;
                }
                default: {
                    std::string shown = (e >= 0x20 && e < 0x7f) ? std::string(1, e) : std::string("?");
                    return fail(here(), "invalid escape '\\" + shown +
                                            "' in string; expected one of \\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX");
                }
                }
                continue;
            }
            if (c < 0x80) {
                out += static_cast<char>(c);
                ++pos_;
                continue;
            }
            size_t n = utf8_length();
            if (n == 0) return fail(here(), "invalid UTF-8 " + char_text(c) + " in string");
            out.append(s_.substr(pos_, n));
            pos_ += n;
        }
    }

    bool parse_array(Value& out, int depth) {
        if (depth > kMaxDepth)
            return fail(here(), "nesting deeper than " + std::to_string(kMaxDepth) + " levels of arrays and objects");
        out.type = Type::Array;
        ++pos_;
        skip_ws();
        if (!at_end() && s_[pos_] == ']') {
            ++pos_;
            return true;
        }
        while (true) {
            skip_ws();
            if (!at_end() && s_[pos_] == ']' && !out.items.empty())
                return fail(here(), "trailing ',' before ']' is not allowed in JSON; expected a value");
            Value item;
            if (!parse_value(item, depth)) return false;
            out.items.push_back(std::move(item));
            skip_ws();
            if (at_end()) return fail(here(), "unexpected end of input; expected ',' or ']' after array element");
            if (s_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (s_[pos_] == ']') {
                ++pos_;
                return true;
            }
            return fail(here(), "expected ',' or ']' after array element, got " +
                                    char_text(static_cast<unsigned char>(s_[pos_])));
        }
    }

    bool parse_object(Value& out, int depth) {
        if (depth > kMaxDepth)
            return fail(here(), "nesting deeper than " + std::to_string(kMaxDepth) + " levels of arrays and objects");
        out.type = Type::Object;
        ++pos_;
        skip_ws();
        if (!at_end() && s_[pos_] == '}') {
            ++pos_;
            return true;
        }
        while (true) {
            skip_ws();
            if (at_end()) return fail(here(), "unexpected end of input; expected a string key");
            if (s_[pos_] != '"') {
                if (s_[pos_] == '}' && !out.items.empty())
                    return fail(here(), "trailing ',' before '}' is not allowed in JSON; expected a string key");
                return fail(here(), "expected a string key, got " + char_text(static_cast<unsigned char>(s_[pos_])));
            }
            Location key_loc = here();
            std::string key;
            if (!parse_string(key)) return false;
            for (size_t i = 0; i < out.keys.size(); ++i) {
                if (out.keys[i] == key)
                    return fail(key_loc, "duplicate key \"" + key + "\"; it was first given at " +
                                             std::to_string(out.key_locs[i].line) + ":" +
                                             std::to_string(out.key_locs[i].column));
            }
            skip_ws();
            if (at_end() || s_[pos_] != ':') {
                if (at_end()) return fail(here(), "unexpected end of input; expected ':' after object key");
                return fail(here(), "expected ':' after object key, got " +
                                        char_text(static_cast<unsigned char>(s_[pos_])));
            }
            ++pos_;
            skip_ws();
            Value item;
            if (!parse_value(item, depth)) return false;
            out.keys.push_back(std::move(key));
            out.key_locs.push_back(key_loc);
            out.items.push_back(std::move(item));
            skip_ws();
            if (at_end()) return fail(here(), "unexpected end of input; expected ',' or '}' after object member");
            if (s_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (s_[pos_] == '}') {
                ++pos_;
                return true;
            }
            return fail(here(), "expected ',' or '}' after object member, got " +
                                    char_text(static_cast<unsigned char>(s_[pos_])));
        }
    }
};

void write_string(std::string& out, const std::string& s) {
    out += '"';
    for (unsigned char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
            if (c < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04X", c);
                out += buf;
            } else {
                out += static_cast<char>(c);
            }
        }
    }
    out += '"';
}

void write(std::string& out, const Value& v) {
    switch (v.type) {
    case Type::Null: out += "null"; break;
    case Type::Bool: out += v.boolean ? "true" : "false"; break;
    case Type::Number: out += number_text(v.number); break;
    case Type::String: write_string(out, v.text); break;
    case Type::Array:
        out += '[';
        for (size_t i = 0; i < v.items.size(); ++i) {
            if (i) out += ',';
            write(out, v.items[i]);
        }
        out += ']';
        break;
    case Type::Object: {
        std::vector<size_t> order(v.keys.size());
        std::iota(order.begin(), order.end(), size_t{0});
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v.keys[a] < v.keys[b]; });
        out += '{';
        for (size_t i = 0; i < order.size(); ++i) {
            if (i) out += ',';
            write_string(out, v.keys[order[i]]);
            out += ':';
            write(out, v.items[order[i]]);
        }
        out += '}';
        break;
    }
    }
}

} // namespace

Result<Value> parse(std::string_view text, const std::string& origin) { return Parser(text, origin).run(); }

std::string number_text(double v) {
    char buf[64];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
    if (ec != std::errc()) return "0";
    return std::string(buf, ptr);
}

std::string canonical(const Value& value) {
    std::string out;
    write(out, value);
    return out;
}

bool equal(const Value& a, const Value& b) {
    if (a.type != b.type) return false;
    switch (a.type) {
    case Type::Null: return true;
    case Type::Bool: return a.boolean == b.boolean;
    case Type::Number: return a.number == b.number && std::signbit(a.number) == std::signbit(b.number);
    case Type::String: return a.text == b.text;
    case Type::Array:
        if (a.items.size() != b.items.size()) return false;
        for (size_t i = 0; i < a.items.size(); ++i)
            if (!equal(a.items[i], b.items[i])) return false;
        return true;
    case Type::Object:
        if (a.items.size() != b.items.size()) return false;
        for (size_t i = 0; i < a.items.size(); ++i) {
            const Value* other = b.find(a.keys[i]);
            if (!other || !equal(a.items[i], *other)) return false;
        }
        return true;
    }
    return false;
}

} // namespace ffc::json

namespace ffc::json {

bool parse_key_path(std::string_view text, std::vector<PathPart>& out) {
    size_t i = 0;
    auto name_char = [&](size_t k, bool first) {
        const unsigned char c = static_cast<unsigned char>(text[k]);
        return std::isalpha(c) || c == '_' || (!first && std::isdigit(c));
    };
    while (true) {
        const size_t start = i;
        while (i < text.size() && name_char(i, i == start)) ++i;
        if (i == start) return false;
        out.push_back({std::string(text.substr(start, i - start)), 0});
        while (i < text.size() && text[i] == '[') {
            const size_t digits = ++i;
            size_t index = 0;
            while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
                if (i - digits > 6) return false;
                index = index * 10 + static_cast<size_t>(text[i] - '0');
                ++i;
            }
            if (i == digits || i >= text.size() || text[i] != ']') return false;
            ++i;
            out.push_back({"", index});
        }
        if (i == text.size()) return true;
        if (text[i] != '.') return false;
        ++i;
    }
}

std::string key_path_text(const std::vector<PathPart>& parts, size_t n) {
    std::string out;
    for (size_t i = 0; i < n && i < parts.size(); ++i) {
        if (parts[i].key.empty()) out += "[" + std::to_string(parts[i].index) + "]";
        else out += (out.empty() ? "" : ".") + parts[i].key;
    }
    return out;
}

std::string put_at_path(Value& root, const std::vector<PathPart>& parts, const Value& value, Location loc) {
    Value* cur = &root;
    for (size_t i = 0; i < parts.size(); ++i) {
        const PathPart& part = parts[i];
        const std::string here = key_path_text(parts, i + 1);
        const std::string parent = i == 0 ? std::string("the scene") : key_path_text(parts, i);
        if (part.key.empty()) {
            if (!cur->is(Type::Array)) return parent + " is " + describe(cur->type) + ", not an array";
            if (part.index >= cur->items.size())
                return here + " does not exist; " + parent + " has " + std::to_string(cur->items.size()) +
                       (cur->items.size() == 1 ? " element" : " elements") + " (array elements are not created)";
            cur = &cur->items[part.index];
            continue;
        }
        if (!cur->is(Type::Object)) return parent + " is " + describe(cur->type) + ", not an object";
        Value* next = cur->find(part.key);
        if (!next) {
            if (i + 1 < parts.size() && parts[i + 1].key.empty())
                return here + " does not exist, so " + key_path_text(parts, i + 2) +
                       " cannot be reached (array elements are not created)";
            cur->keys.push_back(part.key);
            cur->key_locs.push_back(loc);
            cur->items.push_back(Value::make_object(loc));
            next = &cur->items.back();
        }
        cur = next;
    }
    *cur = value;
    return "";
}

bool erase_at_path(Value& root, const std::vector<PathPart>& parts) {
    if (parts.empty()) return false;
    Value* cur = &root;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
        const PathPart& part = parts[i];
        if (part.key.empty()) {
            if (!cur->is(Type::Array) || part.index >= cur->items.size()) return false;
            cur = &cur->items[part.index];
        } else {
            cur = cur->is(Type::Object) ? cur->find(part.key) : nullptr;
            if (!cur) return false;
        }
    }
    const PathPart& last = parts.back();
    if (last.key.empty()) {
        if (!cur->is(Type::Array) || last.index >= cur->items.size()) return false;
        cur->items.erase(cur->items.begin() + static_cast<std::ptrdiff_t>(last.index));
        return true;
    }
    if (!cur->is(Type::Object) || !cur->find(last.key)) return false;
    cur->erase(last.key);
    return true;
}

} // namespace ffc::json
