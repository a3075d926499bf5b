#include "bench/merge.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "bench/results_file.h"

namespace bench {
namespace {

using Json = nlohmann::json;

// The first file of `a` whose path or hash `b` does not share, in words; "" when they agree.
std::string sources_difference(const Json& a, const Json& b) {
    for (size_t s = 0; s < std::max(a.size(), b.size()); ++s) {
        if (s >= a.size() || s >= b.size() || a[s]["scene"] != b[s]["scene"]) return "the scenes";
        const Json &fa = a[s]["files"], &fb = b[s]["files"];
        for (size_t f = 0; f < std::max(fa.size(), fb.size()); ++f) {
            if (f >= fa.size() || f >= fb.size() || fa[f]["path"] != fb[f]["path"])
                return "the files of scene " + a[s]["scene"].get<std::string>();
            if (fa[f]["hash"] != fb[f]["hash"])
                return "the contents of " + fa[f]["path"].get<std::string>() + " (" + fa[f]["hash"].get<std::string>() +
                       " against " + fb[f]["hash"].get<std::string>() + ")";
        }
    }
    return "";
}

}  // namespace

MergedShards merge_shards(const std::vector<std::string>& dirs) {
    if (dirs.size() < 2) throw std::runtime_error("--merge takes the output folders of two or more shards");
    Json merged, shards = Json::array();
    std::map<std::uint64_t, std::string> seen;                   // shard index -> its file
    std::map<std::uint64_t, std::pair<Json, std::string>> rows;  // sweep index -> row, its folder
    std::map<std::string, std::string> ids;                      // row id -> its file
    std::string first_path;
    std::uint64_t count = 0;
    for (const std::string& dir : dirs) {
        const std::string path = dir + "/results.json";
        Json j = read_results_file(path);
        const Json& shard = j["parameters"].value("shard", Json());
        if (shard.is_null())
            throw std::runtime_error(path + ": not a shard's results (no parameters.shard: run with --shard K/N)");
        if (!j.contains("sources"))
            throw std::runtime_error(path + ": records no sources (written by an older shadelab): run the shard again");
        const std::uint64_t index = shard["index"];
        Json params = j["parameters"];
        params["shard"] = nullptr;
        if (merged.is_null()) {
            merged = j;
            merged["parameters"] = params;
            first_path = path;
            count = shard["count"];
        } else {
            if (shard["count"] != count)
                throw std::runtime_error(path + ": a shard of " + shard["count"].dump() + ", " + first_path + " of " +
                                         std::to_string(count));
            for (const auto& [key, value] : params.items())
                if (!merged["parameters"].contains(key) || merged["parameters"][key] != value)
                    throw std::runtime_error(path + ": parameters." + key + " differs from " + first_path +
                                             ": not a shard of the same sweep");
            if (params.size() != merged["parameters"].size())
                throw std::runtime_error(path + ": parameters differ from " + first_path +
                                         ": not a shard of the same sweep");
            const std::string commit = j["machine"]["commit"], first_commit = merged["machine"]["commit"];
            if (commit != first_commit)
                throw std::runtime_error(path + ": made by commit " + commit + ", " + first_path + " by " + first_commit +
                                         ": shards of one sweep come from one build");
            if (const std::string d = sources_difference(merged["sources"], j["sources"]); !d.empty())
                throw std::runtime_error(path + ": " + d + " differ from " + first_path +
                                         ": the shards read different scene files");
        }
        if (seen.count(index))
            throw std::runtime_error(path + ": shard " + std::to_string(index) + " also given as " + seen[index]);
        seen[index] = path;
        shards.push_back(
            {{"shard", std::to_string(index) + "/" + std::to_string(count)}, {"results", path}, {"machine", j["machine"]}});
        for (Json& row : j["configurations"]) {
            const std::uint64_t k = row["index"];
            const std::string id = row["id"];
            if (k % count != index - 1)
                throw std::runtime_error(path + ": configuration " + id + " (index " + std::to_string(k) +
                                         ") does not belong to shard " + std::to_string(index) + "/" +
                                         std::to_string(count));
            if (auto [it, fresh] = ids.emplace(id, path); !fresh)
                throw std::runtime_error(path + ": configuration " + id + " is also in " + it->second);
            rows[k] = {std::move(row), dir};
        }
    }
    for (std::uint64_t k = 1; k <= count; ++k)
        if (!seen.count(k))
            throw std::runtime_error("--merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " missing");
    const std::uint64_t total = merged["parameters"]["sweep_size"];
    if (rows.size() != total)
        throw std::runtime_error("--merge: the shards hold " + std::to_string(rows.size()) + " of the sweep's " +
                                 std::to_string(total) + " configurations (a shard's run incomplete?)");
    // Shards may run on different machines; their timings are then not comparable, which the
    // merged results say instead of hiding.
    std::string differ;
    for (const Json& s : shards)
        for (const char* key : {"device", "driver"})
            if (s["machine"][key] != merged["machine"][key])
                differ += (differ.empty() ? "" : "; ") + s["shard"].get<std::string>() + " ran on " + key + " " +
                          s["machine"][key].get<std::string>();
    merged["machine"]["differs"] =
        differ.empty()
            ? Json(nullptr)
            : Json("shards ran on different machines (the first: " + merged["machine"]["device"].get<std::string>() + ", " +
                   merged["machine"]["driver"].get<std::string>() + "; " + differ +
                   "): timings of different shards are not comparable");
    MergedShards out;
    merged["configurations"] = Json::array();
    for (auto& [k, row] : rows) {
        merged["configurations"].push_back(std::move(row.first));
        out.folders.push_back(row.second);
    }
    merged["shards"] = shards;
    out.results = std::move(merged);
    return out;
}

}  // namespace bench
