// CaseReference: docs/case-reference.md, the reference of every case-file
// key, generated from the schema (caseSchema(): the keys the case reader asks
// for, with type, default, range or names) and one table of meanings keyed by
// dotted path (io/CaseReference.cpp). `cubefsi --case-reference` prints it;
// ctest -R case_reference fails when the file in docs/ differs.
#pragma once

#include "io/CaseReader.hpp"

#include <string>
#include <utility>
#include <vector>

namespace cubefsi {

// (dotted path, meaning) of every key of the schema.
const std::vector<std::pair<std::string, std::string>>& caseKeyMeanings();

// The Markdown of `keys` with their `meanings`. InternalError naming every
// key without a meaning and every meaning of no key (a key renamed or
// removed), so that neither can reach the document.
std::string renderCaseReference(const std::vector<SchemaKey>& keys,
                                const std::vector<std::pair<std::string, std::string>>& meanings);

// renderCaseReference(caseSchema(), caseKeyMeanings()).
std::string caseReferenceMarkdown();

} // namespace cubefsi
