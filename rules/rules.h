// SPDX-License-Identifier: Apache-2.0
// The rules module in one include: Compile() and Program (program.h), the
// incremental Evaluator and Explanation (evaluator.h).
#pragma once

#include "rules/evaluator.h"  // IWYU pragma: export
#include "rules/program.h"    // IWYU pragma: export
