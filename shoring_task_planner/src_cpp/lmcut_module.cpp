// shoring_lmcut: the LM-cut heuristic of shoring_task_planner.heuristics.LMCut as a Python
// extension module (Python C API, no other dependency).
//
// The Python class builds the relaxed task (nodes, operators with their preconditions, effects
// and costs) once; this module keeps it in flat arrays. Once warmed up (its work vectors have
// grown to the task's largest state) the core evaluates a state without allocating; the call
// still reads the state's bytes and the left-out list the Python wrapper builds for it.
// Values are 32-bit: init refuses costs that add up to more than kMaxCostSum, so that no h_max
// value, nor a value plus an operator's cost, overflows.
// It is a step-by-step copy of the Python reference, down to its tie-breaking, so that both
// give the same value on every state (test_lmcut.py):
//   - hmax from the state with one supporter per operator: nodes leave a binary heap in the
//     order (value, node), an operator's supporter is the precondition that met it last;
//   - per round: the goal zone backwards from the goal over operators of cost 0, the cut
//     forwards from the state over supported operators, the cut's cheapest cost added to h,
//     the cut operators made that much cheaper and hmax updated from their effects on (an
//     operator is looked at again only when its supporter fell; the new supporter is the first
//     precondition of highest value, and "supported" lists keep the reference's order).
// Why C++: the planner is Python, but the reference costs 0.3 ms and more per state, and
// optimal search on IPC Logistics evaluates thousands of states (package README, "Beyond the
// thesis"; docs/BENCHMARKS.md, "Task planner against Fast Downward and pyperplan").

#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <new>
#include <queue>
#include <vector>

namespace {

constexpr int kUnreached = INT32_MAX;
// An h_max value is at most the sum of all costs (its supporters form a tree of distinct
// operators) and a relaxed value adds one cost more: both stay below kUnreached.
constexpr long long kMaxCostSum = INT32_MAX / 2 - 1;

// A relaxed task in compressed rows: row i of a table is items[begin[i] .. begin[i + 1]).
struct Rows {
  std::vector<int> begin{0};
  std::vector<int> items;
  void close_row() { begin.push_back(static_cast<int>(items.size())); }
  const int *row(int i) const { return items.data() + begin[i]; }
  int size(int i) const { return begin[i + 1] - begin[i]; }
};

class LMCutCore {
 public:
  int n_nodes = 0;
  int n_ops = 0;
  int n_facts = 0;
  int goal_node = 0;
  int start_node = 0;
  Rows pre, add, pre_of, add_of;  // operator -> nodes; node -> operators
  std::vector<int> base_cost;

  void finish() {
    std::vector<std::vector<int>> pre_lists(n_nodes), add_lists(n_nodes);
    for (int op = 0; op < n_ops; ++op) {
      for (int k = 0; k < pre.size(op); ++k) pre_lists[pre.row(op)[k]].push_back(op);
      for (int k = 0; k < add.size(op); ++k) add_lists[add.row(op)[k]].push_back(op);
    }
    for (int node = 0; node < n_nodes; ++node) {
      pre_of.items.insert(pre_of.items.end(), pre_lists[node].begin(), pre_lists[node].end());
      pre_of.close_row();
      add_of.items.insert(add_of.items.end(), add_lists[node].begin(), add_lists[node].end());
      add_of.close_row();
    }
    cost_.resize(n_ops);
    counter_.resize(n_ops);
    supporter_.resize(n_ops);
    support_value_.resize(n_ops);
    value_.resize(n_nodes);
    zone_.resize(n_nodes);
    supported_.resize(n_nodes);
  }

  // h of the state whose fact bits are `bits` (little-endian), with the operators in
  // `left_out` never firing; -1 when the goal is unreachable.
  long evaluate(const unsigned char *bits, Py_ssize_t n_bytes, const std::vector<int> &left_out) {
    state_nodes_.clear();
    for (Py_ssize_t byte = 0; byte < n_bytes; ++byte) {
      unsigned value = bits[byte];
      while (value) {
        int low = __builtin_ctz(value);
        state_nodes_.push_back(static_cast<int>(byte * 8 + low));
        value &= value - 1;
      }
    }
    state_nodes_.push_back(start_node);
    std::copy(base_cost.begin(), base_cost.end(), cost_.begin());
    for (int op = 0; op < n_ops; ++op) {
      counter_[op] = pre.size(op);
      supporter_[op] = -1;
      support_value_[op] = 0;
    }
    for (int op : left_out) counter_[op] = -1;  // never reaches 0
    std::fill(value_.begin(), value_.end(), kUnreached);
    for (auto &ops : supported_) ops.clear();
    for (int node : state_nodes_) {
      value_[node] = 0;
      heap_.push(key(0, node));
    }
    // -- hmax from the state, with supporters ---------------------------------------------
    while (!heap_.empty()) {
      const auto [v, node] = split(heap_.top());
      heap_.pop();
      if (v > value_[node]) continue;  // an older entry
      const int *ops = pre_of.row(node);
      for (int k = 0, n = pre_of.size(node); k < n; ++k) {
        const int op = ops[k];
        if (--counter_[op]) continue;
        supporter_[op] = node;
        support_value_[op] = v;
        supported_[node].push_back(op);
        relax(op, v + cost_[op]);
      }
    }
    if (value_[goal_node] == kUnreached) return -1;
    long total = 0;
    while (value_[goal_node]) {
      // -- the goal zone: backwards from the goal over operators of cost 0 -----------------
      std::fill(zone_.begin(), zone_.end(), 0);  // 1: goal zone, 2: before the cut
      zone_[goal_node] = 1;
      stack_.assign(1, goal_node);
      while (!stack_.empty()) {
        const int node = stack_.back();
        stack_.pop_back();
        const int *ops = add_of.row(node);
        for (int k = 0, n = add_of.size(node); k < n; ++k) {
          const int op = ops[k];
          const int from = supporter_[op];
          if (from >= 0 && !cost_[op] && zone_[from] != 1) {
            zone_[from] = 1;
            stack_.push_back(from);
          }
        }
      }
      // -- the cut: forwards from the state, over supporters, up to the goal zone ----------
      cut_.clear();
      stack_ = state_nodes_;
      for (int node : stack_) zone_[node] = 2;
      while (!stack_.empty()) {
        const int node = stack_.back();
        stack_.pop_back();
        for (int op : supported_[node]) {
          const int *effects = add.row(op);
          const int n = add.size(op);
          bool in_cut = false;
          for (int k = 0; k < n; ++k) {
            if (zone_[effects[k]] == 1) {
              in_cut = true;
              break;
            }
          }
          if (in_cut) {
            cut_.push_back(op);
            continue;
          }
          for (int k = 0; k < n; ++k) {
            if (!zone_[effects[k]]) {
              zone_[effects[k]] = 2;
              stack_.push_back(effects[k]);
            }
          }
        }
      }
      if (cut_.empty()) return -1;  // cannot happen for a reachable goal: no cut, no progress
      int m = cost_[cut_[0]];
      for (int op : cut_) m = std::min(m, cost_[op]);
      if (m <= 0) return -1;  // likewise: the goal zone holds every operator of cost 0
      total += m;
      // -- hmax again, from the effects of the cheaper operators ---------------------------
      for (int op : cut_) {
        cost_[op] -= m;
        relax(op, support_value_[op] + cost_[op]);
      }
      while (!heap_.empty()) {
        const auto [v, node] = split(heap_.top());
        heap_.pop();
        if (v > value_[node]) continue;
        // The reference walks a copy of the list: operators move away, none arrive.
        moving_ = supported_[node];
        for (int op : moving_) {
          if (support_value_[op] <= v) continue;
          const int *nodes = pre.row(op);
          int best = nodes[0];
          for (int k = 1, n = pre.size(op); k < n; ++k) {
            if (value_[nodes[k]] > value_[best]) best = nodes[k];
          }
          if (best != node) {
            auto &from = supported_[node];
            from.erase(std::find(from.begin(), from.end(), op));
            supported_[best].push_back(op);
            supporter_[op] = best;
          }
          support_value_[op] = value_[best];
          relax(op, value_[best] + cost_[op]);
        }
      }
    }
    return total;
  }

 private:
  using Key = std::uint64_t;  // (value, node): the reference's heap of tuples
  static Key key(int value, int node) {
    return (static_cast<Key>(static_cast<std::uint32_t>(value)) << 32) |
           static_cast<std::uint32_t>(node);
  }
  static std::pair<int, int> split(Key k) {
    return {static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu)};
  }
  void relax(int op, int reached) {
    const int *effects = add.row(op);
    for (int k = 0, n = add.size(op); k < n; ++k) {
      const int e = effects[k];
      if (reached < value_[e]) {
        value_[e] = reached;
        heap_.push(key(reached, e));
      }
    }
  }

  std::vector<int> cost_, counter_, supporter_, support_value_, value_;
  std::vector<unsigned char> zone_;
  std::vector<std::vector<int>> supported_;
  std::vector<int> state_nodes_, stack_, cut_, moving_;
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> heap_;
};

struct LMCutObject {
  PyObject_HEAD LMCutCore *core;
  std::vector<int> *left_out;
};

// One row of ints in [0, limit) from a sequence; false with a ValueError/TypeError naming it.
bool read_row(PyObject *sequence, const char *what, Py_ssize_t index, int limit, Rows &rows) {
  PyObject *fast = PySequence_Fast(sequence, "a row must be a sequence of ints");
  if (!fast) return false;
  const Py_ssize_t n = PySequence_Fast_GET_SIZE(fast);
  PyObject **items = PySequence_Fast_ITEMS(fast);
  for (Py_ssize_t k = 0; k < n; ++k) {
    const long value = PyLong_AsLong(items[k]);
    if (value == -1 && PyErr_Occurred()) {
      Py_DECREF(fast);
      return false;
    }
    if (value < 0 || value >= limit) {
      PyErr_Format(PyExc_ValueError, "%s of operator %zd: node %ld is not in [0, %d)", what, index,
                   value, limit);
      Py_DECREF(fast);
      return false;
    }
    rows.items.push_back(static_cast<int>(value));
  }
  Py_DECREF(fast);
  rows.close_row();
  return true;
}

bool read_table(PyObject *table, const char *what, int limit, Rows &rows, Py_ssize_t &count) {
  PyObject *fast = PySequence_Fast(table, "the operators' nodes must be a sequence of rows");
  if (!fast) return false;
  count = PySequence_Fast_GET_SIZE(fast);
  PyObject **items = PySequence_Fast_ITEMS(fast);
  for (Py_ssize_t i = 0; i < count; ++i) {
    if (!read_row(items[i], what, i, limit, rows)) {
      Py_DECREF(fast);
      return false;
    }
  }
  Py_DECREF(fast);
  return true;
}

int LMCut_init_checked(LMCutObject *self, PyObject *args, PyObject *kwargs) {
  static const char *keywords[] = {"n_nodes", "n_facts", "goal_node", "start_node",
                                   "pre",     "add",     "cost",      nullptr};
  int n_nodes, n_facts, goal_node, start_node;
  PyObject *pre, *add, *cost;
  if (!PyArg_ParseTupleAndKeywords(args, kwargs, "iiiiOOO", const_cast<char **>(keywords), &n_nodes,
                                   &n_facts, &goal_node, &start_node, &pre, &add, &cost)) {
    return -1;
  }
  if (n_nodes <= 0 || n_facts < 0 || n_facts > n_nodes || goal_node < 0 || goal_node >= n_nodes ||
      start_node < 0 || start_node >= n_nodes || start_node < n_facts || goal_node < n_facts) {
    PyErr_Format(PyExc_ValueError,
                 "bad sizes: n_nodes %d, n_facts %d, goal_node %d, start_node %d (facts are the "
                 "first nodes, the goal and start nodes come after them)",
                 n_nodes, n_facts, goal_node, start_node);
    return -1;
  }
  auto core = std::make_unique<LMCutCore>();
  core->n_nodes = n_nodes;
  core->n_facts = n_facts;
  core->goal_node = goal_node;
  core->start_node = start_node;
  Py_ssize_t n_pre = 0, n_add = 0;
  if (!read_table(pre, "precondition", n_nodes, core->pre, n_pre) ||
      !read_table(add, "effect", n_nodes, core->add, n_add)) {
    return -1;
  }
  PyObject *fast = PySequence_Fast(cost, "cost must be a sequence of ints");
  if (!fast) {
    return -1;
  }
  const Py_ssize_t n_cost = PySequence_Fast_GET_SIZE(fast);
  long long cost_sum = 0;
  bool ok = n_pre == n_add && n_pre == n_cost && n_pre <= INT32_MAX;
  if (!ok) {
    PyErr_Format(PyExc_ValueError, "pre, add and cost differ in length: %zd, %zd, %zd", n_pre,
                 n_add, n_cost);
  }
  for (Py_ssize_t i = 0; ok && i < n_cost; ++i) {
    const long value = PyLong_AsLong(PySequence_Fast_GET_ITEM(fast, i));
    if (value == -1 && PyErr_Occurred()) {
      ok = false;
    } else if (value < 0 || value > 1000000) {
      PyErr_Format(PyExc_ValueError, "cost of operator %zd is %ld, not in [0, 1000000]", i, value);
      ok = false;
    } else if (core->pre.size(static_cast<int>(i)) == 0) {
      PyErr_Format(PyExc_ValueError, "operator %zd has no precondition (use the start node)", i);
      ok = false;
    } else {
      core->base_cost.push_back(static_cast<int>(value));
      cost_sum += value;
    }
  }
  if (ok && cost_sum > kMaxCostSum) {
    PyErr_Format(PyExc_ValueError,
                 "the operators' costs add up to %lld, above %lld: h_max values are 32-bit",
                 cost_sum, kMaxCostSum);
    ok = false;
  }
  Py_DECREF(fast);
  if (!ok) {
    return -1;
  }
  core->n_ops = static_cast<int>(n_pre);
  core->finish();
  if (!self->left_out) self->left_out = new std::vector<int>();
  delete self->core;
  self->core = core.release();
  return 0;
}

// No C++ exception crosses the C API (it would terminate the interpreter).
int LMCut_init(LMCutObject *self, PyObject *args, PyObject *kwargs) {
  try {
    return LMCut_init_checked(self, args, kwargs);
  } catch (const std::bad_alloc &) {
    PyErr_NoMemory();
  } catch (const std::exception &error) {
    PyErr_Format(PyExc_RuntimeError, "LMCut: %s", error.what());
  }
  return -1;
}

void LMCut_dealloc(LMCutObject *self) {
  delete self->core;
  delete self->left_out;
  Py_TYPE(self)->tp_free(reinterpret_cast<PyObject *>(self));
}

// h(state_bytes, left_out): the LM-cut value (an int), or inf when the goal is unreachable.
PyObject *LMCut_call_checked(LMCutObject *self, PyObject *args, PyObject *kwargs) {
  if (!self->core) {
    PyErr_SetString(PyExc_RuntimeError, "LMCut is not initialised");
    return nullptr;
  }
  static const char *keywords[] = {"state", "left_out", nullptr};
  Py_buffer state;
  PyObject *left_out = nullptr;
  if (!PyArg_ParseTupleAndKeywords(args, kwargs, "y*|O", const_cast<char **>(keywords), &state,
                                   &left_out)) {
    return nullptr;
  }
  const LMCutCore &core = *self->core;
  const unsigned char *bits = static_cast<const unsigned char *>(state.buf);
  // Every set bit must be a fact: a state of another task is an error, not a wrong value.
  for (Py_ssize_t byte = 0; byte < state.len; ++byte) {
    const long facts_here = core.n_facts - static_cast<long>(byte) * 8;  // bits of facts in it
    const unsigned beyond = facts_here >= 8 ? 0u : facts_here <= 0 ? 0xffu : 0xffu << facts_here;
    if (bits[byte] & beyond) {
      PyErr_Format(PyExc_ValueError, "the state sets a bit beyond the task's %d facts",
                   core.n_facts);
      PyBuffer_Release(&state);
      return nullptr;
    }
  }
  std::vector<int> &left = *self->left_out;
  left.clear();
  if (left_out && left_out != Py_None) {
    PyObject *fast = PySequence_Fast(left_out, "left_out must be a sequence of operator indices");
    if (!fast) {
      PyBuffer_Release(&state);
      return nullptr;
    }
    for (Py_ssize_t k = 0, n = PySequence_Fast_GET_SIZE(fast); k < n; ++k) {
      const long op = PyLong_AsLong(PySequence_Fast_GET_ITEM(fast, k));
      if ((op == -1 && PyErr_Occurred()) || op < 0 || op >= core.n_ops) {
        if (!PyErr_Occurred()) {
          PyErr_Format(PyExc_ValueError, "left_out: operator %ld is not in [0, %d)", op,
                       core.n_ops);
        }
        Py_DECREF(fast);
        PyBuffer_Release(&state);
        return nullptr;
      }
      left.push_back(static_cast<int>(op));
    }
    Py_DECREF(fast);
  }
  long h;
  try {
    h = self->core->evaluate(bits, state.len, left);
  } catch (...) {
    PyBuffer_Release(&state);
    throw;
  }
  PyBuffer_Release(&state);
  if (h < 0) return PyFloat_FromDouble(Py_HUGE_VAL);
  return PyLong_FromLong(h);
}

PyObject *LMCut_call(LMCutObject *self, PyObject *args, PyObject *kwargs) {
  try {
    return LMCut_call_checked(self, args, kwargs);
  } catch (const std::bad_alloc &) {
    return PyErr_NoMemory();
  } catch (const std::exception &error) {
    PyErr_Format(PyExc_RuntimeError, "LMCut: %s", error.what());
  }
  return nullptr;
}

PyTypeObject LMCutType = {PyVarObject_HEAD_INIT(nullptr, 0)};

PyModuleDef module_def = {PyModuleDef_HEAD_INIT, "shoring_lmcut",
                          "LM-cut over the relaxed task of shoring_task_planner.heuristics.LMCut.",
                          -1};

}  // namespace

PyMODINIT_FUNC PyInit_shoring_lmcut(void) {
  LMCutType.tp_name = "shoring_lmcut.LMCut";
  LMCutType.tp_doc =
      "LMCut(n_nodes, n_facts, goal_node, start_node, pre, add, cost): the relaxed task; "
      "call with (state bytes, left-out operators) for h (inf: goal unreachable).";
  LMCutType.tp_basicsize = sizeof(LMCutObject);
  LMCutType.tp_flags = Py_TPFLAGS_DEFAULT;
  LMCutType.tp_new = PyType_GenericNew;
  LMCutType.tp_init = reinterpret_cast<initproc>(LMCut_init);
  LMCutType.tp_dealloc = reinterpret_cast<destructor>(LMCut_dealloc);
  LMCutType.tp_call = reinterpret_cast<ternaryfunc>(LMCut_call);
  if (PyType_Ready(&LMCutType) < 0) return nullptr;
  PyObject *module = PyModule_Create(&module_def);
  if (!module) return nullptr;
  Py_INCREF(&LMCutType);
  if (PyModule_AddObject(module, "LMCut", reinterpret_cast<PyObject *>(&LMCutType)) < 0) {
    Py_DECREF(&LMCutType);
    Py_DECREF(module);
    return nullptr;
  }
  return module;
}
