#include "envs/task_registry.h"

#include <iterator>

#include "common/error.h"

namespace scp {

// Defined in envs/tasks/<name>.cpp. An explicit list, not self-registering static objects: the engine is a static
// library, and the linker leaves out its object files that nothing refers to, so a task that only registered
// itself would silently be missing. A listed task whose file is not built is a link error.
extern const TaskDefinition reach_task;
extern const TaskDefinition push_task;
extern const TaskDefinition reach_point_task;
extern const TaskDefinition push_clear_task;

namespace {

const TaskDefinition* const kTasks[] = {&reach_task, &push_task, &reach_point_task, &push_clear_task};

}  // namespace

int task_count() { return static_cast<int>(std::size(kTasks)); }

const TaskDefinition* task_at(int index) { return index >= 0 && index < task_count() ? kTasks[index] : nullptr; }

const TaskDefinition& find_task(const std::string& name) {
    std::string known;
    for (const TaskDefinition* task : kTasks) {
        if (name == task->name) return *task;
        known += (known.empty() ? "" : ", ") + std::string(task->name);
    }
    fail(SCP_ERR_INVALID_ARGUMENT, "task: expected one of " + known + ", got '" + name + "'");
}

}  // namespace scp
