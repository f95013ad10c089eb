// Runs a command line and captures its exit code, stdout and stderr (for the e2e tests).
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace lithoscan::test {

struct CommandResult {
    int exitCode = -1;
    std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// `args` is passed to /bin/sh after the program; quote anything with spaces yourself.
inline CommandResult runCommand(const std::string& program, const std::string& args,
                                const std::filesystem::path& scratch) {
    const auto outFile = scratch / "stdout.txt";
    const auto errFile = scratch / "stderr.txt";
    const std::string line = "'" + program + "' " + args + " >'" + outFile.string() + "' 2>'" + errFile.string() + "' </dev/null";
    const int status = std::system(line.c_str());
    CommandResult r;
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(outFile);
    r.err = slurp(errFile);
    return r;
}

}  // namespace lithoscan::test
