#include <cstdio>

#include "saco/io/version.hpp"

int main() {
    std::printf("saco %.*s\n", static_cast<int>(saco::version().size()), saco::version().data());
    return 0;
}
