// SPDX-License-Identifier: Apache-2.0
// CppUTest runner for every suite of the host test executable.
#include <CppUTest/CommandLineTestRunner.h>

int main(int argc, char** argv) { return CommandLineTestRunner::RunAllTests(argc, argv); }
