// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
#include "common.hpp"
reid::SpsPipeline<Source, FloatDesc> p;
reid::SpsPipeline<Source, BinaryDesc> q;
int main() { return p.dims() + q.dims() == 8 ? 0 : 1; }
