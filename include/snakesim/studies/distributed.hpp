#pragma once
/// Studies across machines on MPI (optional at build time: SNAKESIM_HAS_MPI
/// when CMake finds MPI). Under `mpirun -np K snakesim sweep|taguchi ...`
/// every rank reads and checks the same input; rank 0 alone owns the output
/// folder, hands out case indices one at a time to whichever rank asks
/// (dynamic load balancing: cases differ in cost), runs cases itself on a
/// second thread, and appends every finished case to the journal, so the
/// table is bitwise the one a single process writes. Without MPI, or when
/// not started by mpirun/srun, everything here is a single process.
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "snakesim/scenario/scenario.hpp"
#include "snakesim/studies/sweep.hpp"

namespace snakesim {

/// Initialises MPI when built with it and started by mpirun or srun (the
/// launcher's environment variables); otherwise does nothing. Call once,
/// first thing in main; finalizeDistributed at the end.
void initDistributed(int* argc, char*** argv);
void finalizeDistributed();

int distributedRank();  ///< 0 in a single process
int distributedSize();  ///< 1 in a single process
inline bool distributedActive() { return distributedSize() > 1; }

/// Rank 0 says whether the study goes ahead (after its check of the output
/// folder); every rank gets the answer.
bool distributedAgree(bool ok_on_rank_0);

/// Thrown on the other ranks when rank 0 refused the study (it reports why).
class StudyRefusedOnRank0 : public std::runtime_error {
 public:
  StudyRefusedOnRank0() : std::runtime_error("rank 0 refused the study") {}
};

/// Opens the study folder on rank 0 only (make() there) and tells the other
/// ranks whether it went ahead: they get nullptr, or StudyRefusedOnRank0
/// when make() threw on rank 0 (which rethrows its error). In a single
/// process: make().
std::unique_ptr<StudyTable> openStudyTableOnRank0(const std::function<std::unique_ptr<StudyTable>()>& make);

/// runCases over the ranks (see the file comment). On rank 0 it returns
/// every case's result (for cases run elsewhere: completed, metric_values,
/// failure, steps, wall time) and calls options.on_finished for each finished
/// case, on rank 0; on the other ranks it returns what they ran.
std::vector<CaseResult> runCasesDistributed(const std::vector<Scenario>& scenarios, const RunCasesOptions& options);
/// The same over cases made on demand (every rank makes the cases it runs).
std::vector<CaseResult> runCasesDistributed(const CaseSource& source, const RunCasesOptions& options);

}  // namespace snakesim
