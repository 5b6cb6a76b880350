#include "thinshell/app/app.hpp"

int main(int argc, char **argv) {
  return thinshell::run(argc, argv);
}
