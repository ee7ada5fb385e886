// SPDX-License-Identifier: MIT
// The drivers' --config FILE: a flat TOML table read with toml++ (compiled once, linked into every driver).
#include "common/cli.hpp"

#include <toml++/toml.h>

namespace cli {

std::vector<ConfigEntry> read_config_file(const std::string& path) {
    const std::string source = "config '" + path + "'";
    if (!std::filesystem::is_regular_file(path)) throw UsageError(source + ": no such file");
    toml::table table;
    try {
        table = toml::parse_file(path);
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
            e = {k, detail::number(f->get()), Kind::floating};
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
