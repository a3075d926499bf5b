// `shadelab bench --merge`: the results of a sweep's shards (--shard K/N), joined into the
// results of the whole sweep, as one run would have written them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

// Reads DIR/results.json of every shard and returns the whole sweep's results.json: the shards'
// parameters (which must agree but for `shard`), every configuration once in sweep order, the
// first shard's machine and ceilings, and each shard's machine under "shards". Throws
// std::runtime_error in one line naming the file: unreadable, not a shard, another sweep, a
// shard given twice or missing.
nlohmann::json merge_shards(const std::vector<std::string>& dirs);

}  // namespace bench
