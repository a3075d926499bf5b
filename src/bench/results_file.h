// results.json read back (bench --merge, bench --compare) as a file anyone may have edited:
// every field is checked against the bench row's table (bench/result_columns.h) before it is
// used, and every error is one line naming the file, the row and the field.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace bench {

// The largest results.json read: a sweep's rows are about 2 KB each.
inline constexpr std::uintmax_t max_results_file_bytes = 256u << 20;

// Reads and checks `path`: shadelab_bench 1; machine (device, driver, cpu, commit, date as
// strings); parameters with a sweep_size of 1 or more and a shard that is null or
// {index, count} with 1 <= index <= count <= 100000; csv_columns equal to this build's; sources,
// when present (see sweep_sources); and configurations whose rows have exactly the table's
// fields, each of its kind, an index below sweep_size, and ids and indices used once. Throws
// std::runtime_error.
nlohmann::json read_results_file(const std::string& path);

// A row's image field ("images/NAME") as a path below `folder`, after checking that it is a
// regular file there (a link is not followed) in a folder images/ that is not a link either.
// Throws std::runtime_error naming `results_path`, the row and the field.
std::filesystem::path shard_image(const std::filesystem::path& folder, const std::string& relative,
                                  const std::string& results_path, const std::string& row_id, const std::string& field);

// What results.json records of the files a sweep read ("sources"): per scene, each file its scene
// was loaded from (the scene file, a glTF it names, their buffers and images) under its label,
// with a hash of its content, so that merge can refuse shards made from different contents.
struct SourceFile {
    std::string label;  // as results.json names it, the same on every machine
    std::string path;   // where it is read here
};
nlohmann::json sweep_sources(const std::vector<std::pair<std::string, std::vector<SourceFile>>>& scene_files);

}  // namespace bench
