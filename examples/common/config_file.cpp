// SPDX-License-Identifier: MIT
// The drivers' --config FILE: a flat TOML table read with toml++ (compiled once, linked into every driver).
#include "common/cli.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <iterator>

namespace cli {

namespace {
/// Inputs on which toml++ 3.3.0 (Debian 12's) has undefined behaviour, found by tests/fuzz/fuzz_config_file.cpp and
/// refused here before toml++ sees them (the message names the line):
///  * a table header whose key does not start with a bare-key character or a quote (`[+a]`, `[[=`, `[[[a]]]`, `[`
///    at the end of a line): toml++ asserts, and with NDEBUG assumes, that it does (fixed upstream in
///    marzer/tomlplusplus#301).  The file is flat, so every table header is refused anyway.
///  * an array or inline table, whose parser asserts (and with NDEBUG assumes) that no value starts with a
///    terminator (`x = [},`).  Arrays and inline tables are refused after parsing anyway.
///  * a non-ASCII character outside a string or comment (`nx = 16é`, a key `é = 1`), after a backslash in a basic
///    string (no TOML escape), or first after a line-ending backslash in a multi-line one: toml++'s
///    is_non_ascii_horizontal_whitespace() reaches __builtin_unreachable() for most code points in U+00A1..U+0499,
///    U+2D4E..U+3147 and U+FBA6..U+FEFE (marzer/tomlplusplus#190, #295; fixed upstream in #305).  Non-ASCII text
///    in strings and comments is read.
///  * a value that starts with a digit and is followed on its line by more than a comment: toml++ reads a value of
///    10 characters with `-` at the 5th and 8th (a date) followed by a space and a digit as the start of a
///    date-time, and asserts (with NDEBUG assumes) that the character after that digit does not end a value
///    (`t = 2000-01-01 0`).  A flat file has one value per line, so only blanks and a comment may follow a number.
/// The scan follows TOML's strings and comments, so a valid flat file (key = number, string or boolean) is never
/// refused by it; toml++ stops at the first error, so the scan only needs to agree with toml++ on the valid part of
/// a file and on the token at which toml++ stops.
void check_toml_subset(const std::string& t, const std::string& source) {
    const auto fail = [&](std::size_t line, const std::string& what) {
        throw UsageError(source + ", line " + std::to_string(line) + ": " + what);
    };
    const auto blank = [](char c) { return c == ' ' || c == '\t'; };
    const auto ascii = [](char c) { return static_cast<unsigned char>(c) < 0x80; };
    const auto value_end = [&](char c) {  // toml++'s is_value_terminator, for ASCII
        return blank(c) || (c >= '\n' && c <= '\r') || c == ']' || c == '}' || c == ',' || c == '#';
    };
    const auto key_start = [](char c) {
        return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
               c == '"' || c == '\'' || c == ']';
    };
    const std::size_t n = t.size();
    std::size_t line = 1, i = t.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // toml++ skips a UTF-8 byte order mark
    bool line_start = true;
    char prev = '\n';      // the last character outside strings and comments that is not blank
    bool first_eq = false;  // prev is the first = of its line (the one between a key and its value)
    bool eq_seen = false;
    while (i < n) {
        const char c = t[i];
        if (c == '\n') { ++line; ++i; line_start = true; prev = '\n'; eq_seen = first_eq = false; continue; }
        if (blank(c)) { ++i; continue; }
        if (line_start && c == '[') {  // a table header
            std::size_t k = i + 1;
            if (k < n && t[k] == '[') ++k;
            while (k < n && blank(t[k])) ++k;
            if (k < n && !key_start(t[k]))
                fail(line, "a malformed table header (the file is flat, key = value with the long option names)");
            line_start = false;
            prev = '\n';  // the header's key may be quoted
            i = k;
            continue;
        }
        if (c == '[' || c == '{')
            fail(line, "an array or inline table (the file is flat: each value a number, a string or a boolean)");
        line_start = false;
        if (c == '#') {  // a comment, to the end of the line
            while (i < n && t[i] != '\n') ++i;
            continue;
        }
        // a string is followed where TOML has one outside arrays and inline tables: a quoted key (segment) at the
        // start of a line or after a dot before the line's first =, or a value after that =.  Elsewhere a quote is
        // taken as a plain character, so that non-ASCII text after it is refused: toml++ may read such a quote as
        // part of a malformed bare value (`0="é`), whose characters it tests for whitespace.
        const bool string_start = prev == '\n' || (prev == '.' && !eq_seen) || (prev == '=' && first_eq);
        if (prev == '=' && first_eq && c >= '0' && c <= '9') {  // a value starting with a digit, then blanks
            std::size_t k = i;
            while (k < n && !value_end(t[k])) ++k;
            while (k < n && blank(t[k])) ++k;
            if (k < n && t[k] != '#' && t[k] != '\n' && t[k] != '\r')
                fail(line, "more than one value on the line (the file is flat: one key = value per line, then at "
                           "most a comment)");
        }
        first_eq = c == '=' && !eq_seen;
        eq_seen = eq_seen || c == '=';
        prev = c;
        if ((c == '"' || c == '\'') && string_start) {
            const bool basic = c == '"', multi = i + 2 < n && t[i + 1] == c && t[i + 2] == c;
            if (!multi && i + 1 < n && t[i + 1] == c) { i += 2; continue; }  // "" or ''
            i += multi ? 3 : 1;
            while (i < n) {
                if (t[i] == c && (!multi || (i + 2 < n && t[i + 1] == c && t[i + 2] == c))) {
                    std::size_t run = 0;  // a multi-line string may end in up to two quotes of its own: """a"""""
                    while (i + run < n && t[i + run] == c && run < (multi ? 5u : 1u)) ++run;
                    i += run;
                    break;
                }
                if (t[i] == '\n') {
                    if (!multi) break;  // an unterminated string: toml++ reports it
                    ++line;
                } else if (basic && t[i] == '\\' && i + 1 < n) {
                    std::size_t k = i + 1;
                    while (multi && k < n && blank(t[k])) ++k;
                    if (k < n && !ascii(t[k]))  // no TOML escape; toml++ tests the character for whitespace
                        fail(line, "a backslash before a non-ASCII character (not a TOML escape)");
                    if (multi && k < n && (t[k] == '\n' || t[k] == '\r')) {  // a line-ending backslash
                        while (k < n && (blank(t[k]) || t[k] == '\n' || t[k] == '\r')) line += t[k++] == '\n';
                        if (k < n && !ascii(t[k]))
                            fail(line, "a non-ASCII character after a line-ending backslash (write it on the line "
                                       "of the backslash, or escape it as \\uXXXX)");
                        i = k;
                        continue;
                    }
                    ++i;  // an escape: the next character does not end the string
                }
                ++i;
            }
            continue;
        }
        if (!ascii(c)) fail(line, "a non-ASCII character outside a string or comment");
        ++i;
    }
}
}  // namespace

std::vector<ConfigEntry> read_config_file(const std::string& path) {
    const std::string source = "config '" + path + "'";
    if (!std::filesystem::is_regular_file(path)) throw UsageError(source + ": no such file");
    std::ifstream in(path, std::ios::binary);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (!in && !in.eof()) throw UsageError(source + ": cannot be read");
    check_toml_subset(text, source);
    toml::table table;
    try {
        table = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw UsageError(source + ", line " + std::to_string(at.line) + ", column " + std::to_string(at.column) +
                         ": " + std::string(e.description()));
    }
    std::vector<ConfigEntry> out;
    for (auto&& [key, node] : table) {
        const std::string k(key.str());
        const std::string where = "key '" + k + "' of " + source + " (line " + std::to_string(key.source().begin.line) + ")";
        ConfigEntry e{k, "", Kind::text};
        if (auto i = node.as_integer()) {
            e = {k, std::to_string(i->get()), Kind::integer};
        } else if (auto f = node.as_floating_point()) {
            const double x = f->get();  // -0.0 as 0: printed "-0", it would read back as the integer 0
            e = {k, detail::number(x == 0 ? 0.0 : x), Kind::floating};
        } else if (auto s = node.as_string()) {
            e = {k, s->get(), Kind::string};
        } else if (auto b = node.as_boolean()) {
            e = {k, b->get() ? "true" : "false", Kind::boolean};
        } else if (node.is_table()) {
            throw UsageError(where + " is a table: the file is flat, key = value with the long option names");
        } else {
            throw UsageError(where + " must be a number, a string or a boolean");
        }
        out.push_back(std::move(e));
    }
    return out;
}

}  // namespace cli
