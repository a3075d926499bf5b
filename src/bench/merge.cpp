#include "bench/merge.h"

#include <fstream>
#include <map>
#include <stdexcept>

namespace bench {
namespace {

nlohmann::json read_shard(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": not JSON (" + std::string(e.what()) + ")");
    }
    if (!j.is_object() || j.value("shadelab_bench", 0) != 1 || !j.contains("configurations") ||
        !j["configurations"].is_array() || !j.contains("parameters") || !j["parameters"].is_object())
        throw std::runtime_error(path + ": not a shadelab bench results.json");
    const nlohmann::json& shard = j["parameters"].value("shard", nlohmann::json(nullptr));
    if (!shard.is_object() || !shard.value("index", nlohmann::json()).is_number_integer() ||
        !shard.value("count", nlohmann::json()).is_number_integer())
        throw std::runtime_error(path + ": not a shard's results (no parameters.shard: run with --shard K/N)");
    return j;
}

}  // namespace

nlohmann::json merge_shards(const std::vector<std::string>& dirs) {
    if (dirs.size() < 2) throw std::runtime_error("--merge takes the output folders of two or more shards");
    nlohmann::json merged, shards = nlohmann::json::array();
    std::map<int, std::string> seen;  // shard index -> its file
    std::map<size_t, nlohmann::json> rows;
    std::string first_path;
    for (const std::string& dir : dirs) {
        const std::string path = dir + "/results.json";
        nlohmann::json j = read_shard(path);
        const int index = j["parameters"]["shard"]["index"], count = j["parameters"]["shard"]["count"];
        nlohmann::json params = j["parameters"];
        params["shard"] = nullptr;
        if (merged.is_null()) {
            merged = j;
            merged["parameters"] = params;
            first_path = path;
        } else {
            if (count != merged["shards_count"].get<int>())
                throw std::runtime_error(path + ": a shard of " + std::to_string(count) + ", " + first_path + " of " +
                                         merged["shards_count"].dump());
            for (const auto& [key, value] : params.items())
                if (!merged["parameters"].contains(key) || merged["parameters"][key] != value)
                    throw std::runtime_error(path + ": parameters." + key + " differs from " + first_path +
                                             ": not a shard of the same sweep");
            if (params.size() != merged["parameters"].size())
                throw std::runtime_error(path + ": parameters differ from " + first_path +
                                         ": not a shard of the same sweep");
        }
        merged["shards_count"] = count;
        if (seen.count(index))
            throw std::runtime_error(path + ": shard " + std::to_string(index) + " also given as " + seen[index]);
        seen[index] = path;
        shards.push_back({{"shard", std::to_string(index) + "/" + std::to_string(count)}, {"machine", j["machine"]}});
        for (const nlohmann::json& row : j["configurations"]) {
            const size_t k = row.value("index", size_t(-1));
            if (k == size_t(-1) || k % size_t(count) != size_t(index - 1))
                throw std::runtime_error(path + ": configuration " + row.value("id", std::string("?")) +
                                         " does not belong to shard " + std::to_string(index) + "/" +
                                         std::to_string(count));
            rows[k] = row;
        }
    }
    const int count = merged["shards_count"];
    for (int k = 1; k <= count; ++k)
        if (!seen.count(k))
            throw std::runtime_error("--merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " missing");
    const size_t total = merged["parameters"].value("sweep_size", size_t(0));
    if (rows.size() != total)
        throw std::runtime_error("--merge: the shards hold " + std::to_string(rows.size()) + " of the sweep's " +
                                 std::to_string(total) + " configurations (a shard's run incomplete?)");
    merged.erase("shards_count");
    merged["configurations"] = nlohmann::json::array();
    for (auto& [k, row] : rows) merged["configurations"].push_back(std::move(row));
    merged["shards"] = shards;
    return merged;
}

}  // namespace bench
