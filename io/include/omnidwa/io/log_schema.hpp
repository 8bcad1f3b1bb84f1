#pragma once
// The log schema's JSON form: how the records of core/include/omnidwa/cycle_record.hpp (one
// planning cycle) and the supervisor's transitions (the event records) are written to
// log.jsonl, one JSON object per line. Enums are written by name (to_string of the enum),
// never as integers. Every field (units, frames) is documented in docs/log.md; a new log
// field goes into cycle_json / transition_json here and into docs/log.md.
#include <string>

#include "omnidwa/cycle_record.hpp"
#include "omnidwa/io/json.hpp"

namespace omnidwa::io {

//! An event record: {t, transition: {from, to, reason, detail[, threat_id][, candidate,
//! candidate_angle_deg][, candidates][, blockage]}}.
Json transition_json(const Transition& tr);
//! {blocked_by, position, arc_length_m, cycles, sampled, feasible, rejected_static,
//! rejected_unknown, rejected_tilt, rejected_unobserved, text} (blockage.hpp; summary.json "stop").
Json blockage_json(const Blockage& b);
//! A cycle record: {t, pose, twist, command, state, mode, status, costs..., evasion..., ...}.
Json cycle_json(const CycleRecord& c);
//! "from -> to: detail" (the trial summary's event text).
std::string transition_text(const Transition& tr);
//! Writes the cycle's event records (its transitions, in order), then its cycle record.
void write_cycle(JsonLinesWriter& log, const CycleRecord& c);

}  // namespace omnidwa::io
