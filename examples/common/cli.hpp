// SPDX-License-Identifier: MIT
// The example drivers' command line: --help, typed options with defaults, exit status 2 on bad input.
// Driver code, not library code.
#pragma once

#include <spmhd/core/errors.hpp>
#if SPMHD_HAS_HDF5
#include <spmhd/io/hdf5.hpp>
#endif

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cli {

/// A bad command line or configuration: the driver prints it with the usage hint and exits with status 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Thrown after --dry-run has printed the resolved configuration: run_main exits with status 0.
struct DryRunDone {};

/// How a value was given: TOML keeps its type, so that `nx = 1.5` or `alpha = "big"` is refused by name.
enum class Kind { text, integer, floating, string, boolean };

/// One key = value of a parameter file, with its TOML type (examples/common/config_file.cpp).
struct ConfigEntry {
    std::string key, value;
    Kind kind = Kind::text;
};
#if SPMHD_HAVE_TOML
/// Reads a flat TOML file; a syntax error, a table or an array is a UsageError naming the file, line and key.
std::vector<ConfigEntry> read_config_file(const std::string& path);
#endif

/// Options common to every driver, which may change between a run and its restart.
struct RunControl {
    double snapshot_dt = 0, checkpoint_dt = 0;  ///< 0: none
    std::string restart;                        ///< checkpoint to continue from ("" = none)
    long progress = 0;                          ///< a progress line to stderr every N steps (0 = never)
    bool dry_run = false;
    double unit_mass = 1, unit_length = 1, unit_time = 1;  ///< code units in g, cm, s
};

class Parser;
namespace detail {
/// The shortest of %.15g, %.16g, %.17g that reads back as exactly x (0.05, not 0.050000000000000003).
inline std::string number(double x) {
    char buf[32];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, x);
        if (std::strtod(buf, nullptr) == x) break;
    }
    return buf;
}

/// The parser of the running driver (set by Parser::parse), read by the shared run loop (run.hpp).
inline const Parser*& active_parser() {
    static const Parser* p = nullptr;
    return p;
}
}  // namespace detail

/// Options take one value (`--name value` or `--name=value`), flags none (`--dry-run`); `--help` prints them all.
/// Values come in layers, later ones overriding: defaults < a checkpoint's (--restart) < --config FILE < command
/// line.  Typed accessors (integer, real, str, flag) check the type and range and name the option or key.
class Parser {
public:
    Parser(std::string program, std::string description) : program_(std::move(program)), about_(std::move(description)) {
        common("config", "", "TOML parameter file: key = value with the long option names (the command line overrides it)");
        common("snapshot-dt", "0", "write DIR/snapshot_NNNN.hdf5 (+ .xmf) every T of simulated time and at the end (0: none)");
        common("checkpoint-dt", "0", "write DIR/checkpoint_NNNN.h5 every T and at the end, for --restart (0: none)");
        common("restart", "", "continue from a checkpoint; its parameters are the defaults, and only the run control "
                              "(tend, out, the output and progress options) may change");
        common("progress", "100", "N: a progress line to stderr every N steps (0: none)");
        common("unit-mass", "1", "code unit of mass in g (recorded in snapshots)");
        common("unit-length", "1", "code unit of length in cm");
        common("unit-time", "1", "code unit of time in s");
        options_.push_back({"dry-run", "", "validate the options and set-up, print the resolved configuration, exit", {}, true, true});
    }

    /// Register an option with its default ("" = no default) and, optionally, the allowed values.
    Parser& option(const std::string& name, const std::string& default_value, const std::string& help,
                   std::vector<std::string> choices = {}) {
        options_.push_back({name, default_value, help, std::move(choices), false, false});
        return *this;
    }

    /// Parse argv, then the --restart checkpoint's and the --config file's values beneath it.  Returns false if
    /// --help was printed (exit 0).  Throws UsageError on bad input.
    bool parse(int argc, char** argv) {
        detail::active_parser() = this;
        std::map<std::string, Value> cmd;
        for (int i = 1; i < argc; ++i) {
            std::string arg = argv[i];
            if (arg == "--help" || arg == "-h") { print_help(std::cout); return false; }
            if (arg.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + arg + "'");
            std::string name = arg.substr(2), value;
            const auto eq = name.find('=');
            if (eq != std::string::npos) { value = name.substr(eq + 1); name = name.substr(0, eq); }
            const Option* opt = find(name);
            if (!opt) throw UsageError("unknown option '--" + name + "'");
            if (eq == std::string::npos) {
                if (opt->flag) value = "true";
                else if (i + 1 >= argc) throw UsageError("option '--" + name + "' needs a value");
                else value = argv[++i];
            }
            cmd[name] = {value, Kind::text, "command line"};
        }
        for (const auto& [k, v] : cmd) check_choice(k, v);
        if (auto it = cmd.find("restart"); it != cmd.end() && !it->second.value.empty()) load_checkpoint(it->second.value);
        std::string config;
        if (auto it = cmd.find("config"); it != cmd.end()) config = it->second.value;
        if (!config.empty()) load_config(config);
        for (auto& [k, v] : cmd) values_[k] = v;
        if (restarting_) check_restart_consistency();
        return true;
    }

    bool given(const std::string& name) const { return values_.count(name) != 0; }

    std::string str(const std::string& name) const {
        const Value v = value(name);
        if (v.kind != Kind::text && v.kind != Kind::string)
            throw UsageError(describe(name) + ": expected a string, got " + kind_name(v.kind) + " " + v.value);
        return v.value;
    }

    long integer(const std::string& name, long lo, long hi) const {
        const Value val = value(name);
        const std::string& s = val.value;
        if (val.kind != Kind::text && val.kind != Kind::integer)
            throw UsageError(describe(name) + ": expected an integer, got " + kind_name(val.kind) + " " + s);
        long v = 0;
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || p != s.data() + s.size())
            throw UsageError(describe(name) + ": '" + s + "' is not an integer");
        if (v < lo || v > hi)
            throw UsageError(describe(name) + " = " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }

    double real(const std::string& name, double lo, double hi) const {
        const Value val = value(name);
        const std::string& s = val.value;
        if (val.kind != Kind::text && val.kind != Kind::integer && val.kind != Kind::floating)
            throw UsageError(describe(name) + ": expected a number, got " + kind_name(val.kind) + " " + s);
        std::size_t used = 0;
        double v = 0;
        try { v = std::stod(s, &used); } catch (const std::exception&) { used = 0; }
        if (used != s.size() || s.empty() || !std::isfinite(v))
            throw UsageError(describe(name) + ": '" + s + "' is not a finite number");
        if (v < lo || v > hi)
            throw UsageError(describe(name) + " = " + s + " is outside [" + spmhd::detail::cat(lo) + ", " +
                             spmhd::detail::cat(hi) + "]");
        return v;
    }

    bool flag(const std::string& name) const {
        const Value v = value(name);
        if (v.kind == Kind::boolean || v.kind == Kind::text) {
            if (v.value == "true" || v.value == "1" || v.value == "on") return true;
            if (v.value.empty() || v.value == "false" || v.value == "0" || v.value == "off") return false;
        }
        throw UsageError(describe(name) + ": expected true or false, got " + kind_name(v.kind) + " " + v.value);
    }

    /// The common options, checked.
    RunControl run_control() const {
        RunControl rc;
        rc.snapshot_dt = real("snapshot-dt", 0, 1e30);
        rc.checkpoint_dt = real("checkpoint-dt", 0, 1e30);
        rc.restart = str("restart");
        rc.progress = integer("progress", 0, 1000000000);
        rc.dry_run = flag("dry-run");
        rc.unit_mass = real("unit-mass", 1e-300, 1e300);
        rc.unit_length = real("unit-length", 1e-300, 1e300);
        rc.unit_time = real("unit-time", 1e-300, 1e300);
        return rc;
    }

    /// Every option with its resolved value and where that came from, in registration order.
    struct Resolved { std::string name, value, source; bool common; };
    std::vector<Resolved> resolved() const {
        std::vector<Resolved> out;
        for (const auto& o : options_) {
            const auto it = values_.find(o.name);
            out.push_back({o.name, it != values_.end() ? it->second.value : o.default_value,
                           it != values_.end() ? it->second.source : "default", o.common});
        }
        return out;
    }

    /// The resolved configuration as a TOML file that --config reads back.
    void print_config(std::ostream& os) const {
        os << "# " << program_ << ": resolved configuration (defaults < checkpoint < --config < command line)\n";
        for (const auto& r : resolved()) {
            // an empty value given in a file or on the command line is printed: it may differ from the default
            if (r.name == "dry-run" || r.name == "config" || (r.value.empty() && r.name != "restart" && r.source == "default")) {
                if (r.name != "dry-run" && r.name != "config") os << "# " << r.name << " = (the driver's default)\n";
                continue;
            }
            os << r.name << " = " << toml_literal(r.name, r.value) << "  # " << r.source << '\n';
        }
    }

    void print_help(std::ostream& os) const {
        os << "usage: " << program_ << " [options]\n" << about_ << "\n\noptions:\n";
        os << "  --help                 print this help and exit\n";
        for (int pass = 0; pass < 2; ++pass) {
            if (pass == 1) os << "\nrun control (every driver; keys of --config FILE too):\n";
            for (const auto& o : options_) {
                if (o.common != (pass == 1)) continue;
                std::string head = "  --";
                head += o.name;
                if (!o.flag) head.append(" ").append(o.choices.empty() ? std::string("VALUE") : join(o.choices));
                os << head << (head.size() < 24 ? std::string(24 - head.size(), ' ') : "\n" + std::string(24, ' ')) << o.help;
                if (!o.default_value.empty()) os << " (default " << o.default_value << ")";
                os << '\n';
            }
        }
        os << "\noutput: DIR/final.csv (one row per particle), DIR/globals.csv (one row per step); with HDF5, snapshots\n"
              "and checkpoints as above\n"
              "exit status: 0 success, 2 bad command line, configuration or input, 3 physical failure, 1 other error\n";
    }

    const std::string& program() const noexcept { return program_; }

    /// Counts the simulations run in this process (the shared run loop refuses restarts for more than one).
    int next_run() const noexcept { return runs_++; }

private:
    struct Option { std::string name, default_value, help; std::vector<std::string> choices; bool flag, common; };
    struct Value { std::string value; Kind kind = Kind::text; std::string source; };

    void common(const std::string& name, const std::string& def, const std::string& help) {
        options_.push_back({name, def, help, {}, false, true});
    }

    const Option* find(const std::string& name) const {
        for (const auto& o : options_) if (o.name == name) return &o;
        return nullptr;
    }

    Value value(const std::string& name) const {
        if (auto it = values_.find(name); it != values_.end()) return it->second;
        const Option* opt = find(name);
        if (!opt) throw std::logic_error("cli: option '--" + name + "' was never registered");
        return {opt->default_value, Kind::text, "default"};
    }

    /// "option '--nx'", "key 'nx' of config 'run.toml'" or "key 'nx' of checkpoint 'c.h5'".
    std::string describe(const std::string& name) const {
        const auto it = values_.find(name);
        if (it == values_.end() || it->second.source == "command line") return "option '--" + name + "'";
        return "key '" + name + "' of " + it->second.source;
    }

    static const char* kind_name(Kind k) {
        switch (k) {
            case Kind::integer: return "the integer";
            case Kind::floating: return "the float";
            case Kind::string: return "the string";
            case Kind::boolean: return "the boolean";
            default: return "";
        }
    }

    void check_choice(const std::string& name, const Value& v) const {
        const Option* opt = find(name);
        if (!opt || opt->choices.empty()) return;
        bool ok = false;
        for (const auto& c : opt->choices) ok = ok || c == v.value;
        if (!ok) {
            const std::string who = v.source == "command line" ? "option '--" + name + "'" : "key '" + name + "' of " + v.source;
            throw UsageError(who + ": '" + v.value + "' is not one of " + join(opt->choices));
        }
    }

    void load_config(const std::string& path) {
#if SPMHD_HAVE_TOML
        const std::string source = "config '" + path + "'";
        for (auto& e : read_config_file(path)) {
            const Option* opt = find(e.key);
            if (!opt) {
                std::string known;
                for (const auto& o : options_) known += (known.empty() ? "" : ", ") + o.name;
                throw UsageError(source + ": unknown key '" + e.key + "' (known keys: " + known + ")");
            }
            if (e.key == "config") throw UsageError(source + ": key 'config' cannot name another file");
            Value v{e.value, e.kind, source};
            if (!opt->choices.empty() && e.kind != Kind::string && e.kind != Kind::integer)
                throw UsageError("key '" + e.key + "' of " + source + ": expected one of " + join(opt->choices) +
                                 ", got " + kind_name(e.kind) + " " + e.value);
            check_choice(e.key, v);
            values_[e.key] = v;
        }
#else
        throw UsageError("--config " + path + ": this build has no TOML support (apt-get install libtomlplusplus-dev, "
                         "then reconfigure)");
#endif
    }

    /// The checkpoint's recorded options become the defaults; /Parameters also names the driver that wrote it.
    void load_checkpoint(const std::string& path);

    /// Options other than the run control must keep the checkpoint's values (numerically, for numbers).
    void check_restart_consistency() const {
        for (const auto& o : options_) {
            if (o.common || o.name == "tend" || o.name == "out") continue;
            const auto ck = from_checkpoint_.find(o.name);
            const auto now = values_.find(o.name);
            const std::string was = ck != from_checkpoint_.end() ? ck->second : o.default_value;
            const std::string is = now != values_.end() ? now->second.value : o.default_value;
            if (same_value(was, is)) continue;
            throw UsageError(describe(o.name) + " = " + is + " differs from the value " + was + " in the checkpoint: a "
                             "restart continues the same run (only tend, out and the run-control options may change)");
        }
    }

    static bool same_value(const std::string& a, const std::string& b) {
        if (a == b) return true;
        std::size_t ua = 0, ub = 0;
        try {
            const double x = std::stod(a, &ua), y = std::stod(b, &ub);
            return ua == a.size() && ub == b.size() && x == y;
        } catch (const std::exception&) {
            return false;
        }
    }

    /// False for an integer literal (no '.', 'e' or 'E') that does not read back as a TOML integer: beyond 64 bits
    /// (e.g. a 55-digit string) or not as std::to_string writes it (e.g. "007"); such text is printed quoted.
    static bool reads_back_as_number(const std::string& v) {
        if (v.find_first_of(".eE") != std::string::npos) return true;  // a float
        try {
            std::size_t used = 0;
            const long long i = std::stoll(v, &used);
            return used == v.size() && std::to_string(i) == v;
        } catch (const std::exception&) {
            return false;  // out of range or not a number
        }
    }

    std::string toml_literal(const std::string& name, const std::string& v) const {
        const auto it = values_.find(name);
        const Kind k = it != values_.end() ? it->second.kind : Kind::text;
        if (k == Kind::integer || k == Kind::floating || k == Kind::boolean) return v;
        const Option* opt = find(name);
        if (opt && opt->flag) return v.empty() ? "false" : v;
        // a number stays a number (TOML integer or float); everything else is a quoted string
        std::size_t used = 0;
        bool numeric = false;
        try { std::stod(v, &used); numeric = used == v.size() && !v.empty() && v.find_first_not_of("0123456789+-.eE") == std::string::npos; }
        catch (const std::exception&) {}
        if (numeric && (opt == nullptr || opt->choices.empty() || name == "dim") && reads_back_as_number(v)) return v;
        // a TOML basic string: quote, backslash and the control characters escaped (a string from a --config file
        // may hold any of them)
        std::string q = "\"";
        for (char c : v) {
            const auto u = static_cast<unsigned char>(c);
            if (c == '"' || c == '\\') {
                q += '\\';
                q += c;
            } else if (c == '\n') {
                q += "\\n";
            } else if (c == '\t') {
                q += "\\t";
            } else if (u < 0x20 || u == 0x7f) {
                static constexpr char hex[] = "0123456789ABCDEF";
                q += "\\u00";
                q += hex[u >> 4];
                q += hex[u & 15];
            } else {
                q += c;
            }
        }
        return q + "\"";
    }

    static std::string join(const std::vector<std::string>& v) {
        std::string s;
        for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "|" : "") + v[i];
        return s;
    }
    std::string program_, about_;
    std::vector<Option> options_;
    std::map<std::string, Value> values_;
    std::map<std::string, std::string> from_checkpoint_;
    bool restarting_ = false;
    mutable int runs_ = 0;
};

inline void Parser::load_checkpoint(const std::string& path) {
#if SPMHD_HAS_HDF5
    namespace h5 = spmhd::io::h5;
    std::map<std::string, std::string> params;
    try {
        auto file = h5::open_file(path);
        if (!h5::exists(file.id(), "Checkpoint"))
            throw UsageError("--restart " + path + ": not a checkpoint (no /Checkpoint group; a snapshot?)");
        auto g = h5::open_group(file.id(), "Parameters", path);
        for (const auto& k : h5::attribute_names(g.id())) params[k] = h5::read_string_attribute(g.id(), k, path);
    } catch (const h5::Error& e) {
        throw UsageError(std::string("--restart: ") + e.what());
    }
    const std::string source = "checkpoint '" + path + "'";
    if (params["Run:driver"] != program_)
        throw UsageError("--restart " + path + ": written by driver '" + params["Run:driver"] + "', not " + program_);
    restarting_ = true;
    for (const auto& [k, v] : params) {
        if (k.find(':') != std::string::npos) continue;  // "Physics:...", "Run:...": recorded, not options
        const Option* opt = find(k);
        if (!opt) throw UsageError(source + ": option '" + k + "' is unknown to " + program_);
        from_checkpoint_[k] = v;
        if (k == "restart" || k == "config" || k == "dry-run" || v.empty()) continue;
        values_[k] = {v, Kind::text, source};
    }
#else
    throw UsageError("--restart " + path + ": this build has no HDF5 (apt-get install libhdf5-dev, then reconfigure)");
#endif
}

/// Create the output directory (and parents); a UsageError if that is impossible.  Not with --dry-run.
inline std::string prepare_output(const std::string& dir) {
    if (const Parser* p = detail::active_parser(); p && p->flag("dry-run")) {
        // --dry-run writes nothing under DIR: a driver's own files go to a scratch directory removed at exit
        struct Scratch {
            std::filesystem::path path = std::filesystem::temp_directory_path() /
                                         ("spmhd-dry-run-" + std::to_string(std::random_device{}()));
            Scratch() { std::filesystem::create_directories(path); }
            ~Scratch() { std::error_code ec; std::filesystem::remove_all(path, ec); }
        };
        static const Scratch scratch;
        return scratch.path.string();
    }
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir)) throw UsageError("cannot create output directory '" + dir + "'");
    return dir;
}

/// Map a run-time dimension to a template (the one place a driver pays for 1D, 2D and 3D).
template <class F>
decltype(auto) dispatch_dim(int dim, F&& f) {
    switch (dim) {
        case 1: return f.template operator()<1>();
        case 2: return f.template operator()<2>();
        case 3: return f.template operator()<3>();
        default: throw UsageError("--dim must be 1, 2 or 3");
    }
}

/// Run a driver body with the exit-status contract: 0 ok, 2 bad input, 3 physical failure, 1 other.
template <class F>
int run_main(const Parser& parser, F&& body) {
    try {
        body();
        return 0;
    } catch (const DryRunDone&) {
        return 0;
    } catch (const UsageError& e) {
        std::cerr << parser.program() << ": " << e.what() << "\n(try --help)\n";
        return 2;
    } catch (const std::invalid_argument& e) {
        std::cerr << parser.program() << ": invalid input: " << e.what() << '\n';
        return 2;
    } catch (const spmhd::PhysicsError& e) {
        std::cerr << parser.program() << ": physical failure: " << e.what() << '\n';
        return 3;
    } catch (const std::exception& e) {
        std::cerr << parser.program() << ": error: " << e.what() << '\n';
        return 1;
    }
}

}  // namespace cli
