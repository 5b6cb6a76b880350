// Small shims over PETSc 3.18 (Debian bookworm).
#pragma once
#include <petscsys.h>

#ifndef PETSC_SUCCESS
#define PETSC_SUCCESS 0
#endif
