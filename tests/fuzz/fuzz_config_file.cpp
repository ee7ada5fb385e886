// SPDX-License-Identifier: MIT
// libFuzzer harness for the drivers' parameter file (--config FILE, examples/common/config_file.cpp with toml++):
// any byte string, written to a file, goes through cli::Parser::parse as `driver --config FILE` with the options of
// examples/shock_tube.cpp, and then through the typed accessors that driver calls.  Promised: a syntax error, an
// unknown key, a table or an array, a wrong type or a value out of range is a cli::UsageError that names the file;
// nothing else escapes (any other exception is reported as a crash), and there is no crash, hang, leak or undefined
// behaviour.  An accepted file must also survive the round trip of --dry-run: the resolved configuration that
// print_config writes, read back with --config, resolves to the same values (but for config and dry-run, which it
// leaves out).
// Built and run by scripts/fuzz.sh (clang, -fsanitize=fuzzer,address,undefined); seeds in tests/fuzz/corpus/config_file/.
#include "common/cli.hpp"
#include "shock_tube_options.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {
/// One pair of scratch files per fuzzing process.
std::string scratch(const char* which) {
    return "/tmp/spmhd_fuzz_config_" + std::to_string(::getpid()) + which + ".toml";
}

bool spit(const std::string& path, const void* data, std::size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = size == 0 || std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
}

/// The options of examples/shock_tube.cpp (besides the common run control every driver has).
cli::Parser shock_tube_parser() {
    cli::Parser args("fuzz_config_file", "the shock_tube driver's options");
    cli::declare_shock_tube_options(args);
    return args;
}

/// Parses `--config path` and reads every option as the driver does (examples/shock_tube.cpp, with its ranges); throws cli::UsageError on bad input.
void parse_and_read(cli::Parser& args, const std::string& path) {
    std::string a0 = "fuzz_config_file", a1 = "--config", a2 = path;
    char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
    if (!args.parse(3, argv)) return;
    (void)args.run_control();
    (void)args.integer("dim", 1, 3);
    (void)args.integer("nx", 8, 100000);
    if (args.given("tend")) (void)args.real("tend", 0, 1e3);
    (void)args.str("problem");
    (void)args.str("out");
    (void)args.str("av");
    (void)args.str("divb");
    for (const char* name : {"alpha", "beta", "alpha-u", "alpha-b"}) (void)args.real(name, 0, 10);
}

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "fuzz_config_file: %s\n", what.c_str());
    std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = scratch("a");
    if (!spit(path, data, size)) return 0;
    auto args = shock_tube_parser();
    try {
        parse_and_read(args, path);
    } catch (const cli::UsageError& e) {
        // refused: the documented behaviour, with a message that names the file
        if (std::string(e.what()).find(path) == std::string::npos) fail("the error does not name the file: " + std::string(e.what()));
        return 0;
    }
    // accepted: the resolved configuration, as --dry-run prints it, must read back to the same values
    std::ostringstream printed;
    args.print_config(printed);
    const std::string again = scratch("b"), text = printed.str();
    if (!spit(again, text.data(), text.size())) return 0;
    auto reread = shock_tube_parser();
    try {
        parse_and_read(reread, again);
    } catch (const cli::UsageError& e) {
        fail("the printed configuration does not read back: " + std::string(e.what()) + "\n--- printed:\n" + text);
    }
    const auto before = args.resolved(), after = reread.resolved();
    for (std::size_t i = 0; i < before.size(); ++i)
        if (before[i].name != "config" && before[i].name != "dry-run" && before[i].value != after[i].value)
            fail("option '" + before[i].name + "' resolved to '" + before[i].value + "', after the round trip to '" +
                 after[i].value + "'\n--- printed:\n" + text);
    return 0;
}
