// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands.h"
#include "process_memory.h"

int main(int argc, char** argv) {
  hullmap::cli::prepareProcessMemory();
  return hullmap::cli::runHullmap(argc, argv);
}
