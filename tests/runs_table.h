// Test support: a campaign database's runs table as text, every row in run order and every
// number to the bit (%a), so two tables compare equal only when they are equal.
#pragma once

#include <cstdio>
#include <string>

#include "tl/campaign/sqlite_db.h"

namespace tl::testing {

inline std::string DumpRunsTable(const std::string& path) {
  SqliteDb db(path, true);
  SqliteStmt q = db.Prepare("SELECT * FROM runs ORDER BY run_index");
  std::string out;
  while (q.Step()) {
    for (int c = 0; c < q.ColumnCount(); ++c) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%a", q.ColumnDouble(c));
      out += q.IsNull(c) ? "NULL" : q.IsText(c) ? q.ColumnText(c) : buf;
      out += '|';
    }
    out += '\n';
  }
  return out;
}

}  // namespace tl::testing
