#pragma once
// Precomputed tables shared by the evaluations of a run.
//
// Each point of a sweep runs in its own process, forked from the job's (see docs/architecture.md);
// a table one point computed (a tabulated kernel, say) would be computed again by every later
// point. A table stored here in a point's process is written, when the point ends, to a file
// that the job's process reads back (as FFTW wisdom), so that the points forked after it
// inherit the table instead of computing it.
//
// A key must name everything the values depend on (the function, its parameters, the numerics
// version where the algorithm may change): the values under one key are the same whichever
// process computed them, so results do not depend on the order in which points run. The store
// is thread-safe; it holds at most kSharedTablesCapacity doubles in all (beyond that a table is
// returned but not kept).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tribosim::numerics {

inline constexpr std::size_t kSharedTablesCapacity = std::size_t{1} << 25;  // doubles (256 MiB)

using SharedTable = std::shared_ptr<const std::vector<double>>;

// The table stored under `key` (by this process, its parent before the fork, or imported), or null.
SharedTable find_shared_table(const std::string& key);
// Stores `values` under `key` and returns the stored table; when the key is already present its
// table is returned and `values` dropped (equal keys mean equal values).
SharedTable store_shared_table(const std::string& key, std::vector<double> values);

// The table under `key`; when there is none, `compute()` gives it and it is stored.
SharedTable shared_table(const std::string& key, const std::function<std::vector<double>()>& compute);

// Writes the tables stored by this process since it was forked (or started) to `path`; writes
// nothing and returns true when there are none. False when the file cannot be written.
bool export_new_shared_tables(const std::string& path);
// Reads a file of export_new_shared_tables into this process's store. A missing, truncated or
// foreign file adds nothing and returns false (all or nothing).
bool import_shared_tables(const std::string& path);
// Marks every table stored so far as inherited (not new): called in a point's process right after
// the fork, so that it exports only what it computed itself.
void mark_shared_tables_inherited();

std::size_t shared_tables_count();
std::size_t shared_tables_doubles();
void clear_shared_tables();

}  // namespace tribosim::numerics
