// `shadelab bench --merge`: the results of a sweep's shards (--shard K/N), joined into the
// results of the whole sweep, as one run would have written them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

// Reads DIR/results.json of every shard (checked by bench/results_file.h) and returns the whole
// sweep's results.json: the shards' parameters (which must agree but for `shard`), every
// configuration once in sweep order, the first shard's machine and ceilings, and each shard's
// machine under "shards"; machine.differs says so when the shards ran on different devices or
// drivers. Throws std::runtime_error in one line naming the file: unreadable or malformed, not a
// shard, another sweep, another commit, other contents of a scene file, a shard given twice or
// missing, a configuration twice or missing.
struct MergedShards {
    nlohmann::json results;
    std::vector<std::string> folders;  // the shard folder of each of results' configurations
};
MergedShards merge_shards(const std::vector<std::string>& dirs);

}  // namespace bench
