#include "tribosim/numerics/shared_tables.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <utility>

namespace tribosim::numerics {

namespace {

constexpr char kMagic[] = "tribosim shared tables 1\n";

struct Store {
    std::mutex mutex;
    std::map<std::string, SharedTable> tables;
    std::vector<std::string> new_keys;  // stored here since the fork, in order
    std::size_t doubles = 0;
};

Store& store() {
    static auto* instance = new Store;  // never destroyed: tables may be used during static destruction
    return *instance;
}

// insert under the lock; returns the stored table (or the given one when over capacity)
SharedTable insert(Store& s, const std::string& key, SharedTable table, bool is_new) {
    if (auto it = s.tables.find(key); it != s.tables.end()) return it->second;
    if (s.doubles + table->size() > kSharedTablesCapacity) return table;
    s.doubles += table->size();
    s.tables.emplace(key, table);
    if (is_new) s.new_keys.push_back(key);
    return table;
}

}  // namespace

SharedTable find_shared_table(const std::string& key) {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    auto it = s.tables.find(key);
    return it == s.tables.end() ? nullptr : it->second;
}

SharedTable store_shared_table(const std::string& key, std::vector<double> values) {
    auto table = std::make_shared<const std::vector<double>>(std::move(values));
    Store& s = store();
    std::lock_guard lock(s.mutex);
    return insert(s, key, std::move(table), true);
}

SharedTable shared_table(const std::string& key, const std::function<std::vector<double>()>& compute) {
    if (SharedTable found = find_shared_table(key)) return found;
    return store_shared_table(key, compute());  // computed outside the lock; equal keys give equal tables
}

bool export_new_shared_tables(const std::string& path) {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    if (s.new_keys.empty()) return true;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) return false;
    out.write(kMagic, sizeof(kMagic) - 1);
    const std::uint64_t count = s.new_keys.size();
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    for (const std::string& key : s.new_keys) {
        const SharedTable& table = s.tables.at(key);
        const std::uint64_t key_size = key.size(), values = table->size();
        out.write(reinterpret_cast<const char*>(&key_size), sizeof key_size);
        out.write(key.data(), static_cast<std::streamsize>(key.size()));
        out.write(reinterpret_cast<const char*>(&values), sizeof values);
        out.write(reinterpret_cast<const char*>(table->data()), static_cast<std::streamsize>(values * sizeof(double)));
    }
    out.flush();
    return static_cast<bool>(out);
}

bool import_shared_tables(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    char magic[sizeof(kMagic) - 1];
    if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) return false;
    std::uint64_t count = 0;
    if (!in.read(reinterpret_cast<char*>(&count), sizeof count)) return false;
    std::vector<std::pair<std::string, SharedTable>> read;
    std::size_t total = 0;
    for (std::uint64_t n = 0; n < count; ++n) {
        std::uint64_t key_size = 0, values = 0;
        if (!in.read(reinterpret_cast<char*>(&key_size), sizeof key_size) || key_size > 4096) return false;
        std::string key(key_size, '\0');
        if (!in.read(key.data(), static_cast<std::streamsize>(key_size))) return false;
        if (!in.read(reinterpret_cast<char*>(&values), sizeof values)) return false;
        total += values;
        if (total > kSharedTablesCapacity) return false;
        std::vector<double> table(values);
        if (!in.read(reinterpret_cast<char*>(table.data()), static_cast<std::streamsize>(values * sizeof(double))))
            return false;
        read.emplace_back(std::move(key), std::make_shared<const std::vector<double>>(std::move(table)));
    }
    if (in.peek() != std::char_traits<char>::eof()) return false;  // trailing bytes: not our file
    Store& s = store();
    std::lock_guard lock(s.mutex);
    for (auto& [key, table] : read) insert(s, key, std::move(table), false);
    return true;
}

void mark_shared_tables_inherited() {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    s.new_keys.clear();
}

std::size_t shared_tables_count() {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    return s.tables.size();
}

std::size_t shared_tables_doubles() {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    return s.doubles;
}

void clear_shared_tables() {
    Store& s = store();
    std::lock_guard lock(s.mutex);
    s.tables.clear();
    s.new_keys.clear();
    s.doubles = 0;
}

}  // namespace tribosim::numerics
