// The RL tasks by name, in a fixed order: what scp_task_name() lists and scp_env_options.task names.
#pragma once

#include <string>

#include "envs/task.h"

namespace scp {

int task_count();
// nullptr for an index outside [0, task_count()).
const TaskDefinition* task_at(int index);
// The task called name; an unknown name is SCP_ERR_INVALID_ARGUMENT listing the known ones.
const TaskDefinition& find_task(const std::string& name);

}  // namespace scp
