// gltf-preview report merge A.json B.json ... -o ALL.json: one --report from a batch's
// shards (docs/scale.md).
#pragma once

#include <string>
#include <vector>

namespace gp {

// The most severe of two exit codes in cli.md's order: 3, 6, 7, 2, 5, 4, 0.
int worseExitCode(int a, int b);

// `args` are the words after "report". Prints one line per problem on stderr; returns the
// exit code: 0, 1 (usage), 2 (a shard report missing, unreadable or not a report: named,
// and the merge of the others is still written), 7 (-o not written).
int reportCommand(const std::vector<std::string>& args);

}  // namespace gp
