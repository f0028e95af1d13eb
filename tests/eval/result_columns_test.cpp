// `seqsync eval --help` and the lines under eval's table explain every column of the table with the
// words of result_columns() (the report's legend uses them too: report_test.cpp).
#include "seqsync/eval/result_columns.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <regex>
#include <set>

#include "../file_util.hpp"

namespace seqsync::eval {
namespace {

std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
    EXPECT_EQ(::pclose(p), 0) << command;
  }
  return out;
}

TEST(ResultColumns, EvalHelpExplainsEveryTableColumn) {
  const std::string help = output_of("'" + test::cli_path() + "' eval --help 2>&1");
  ASSERT_NE(help.find("--trials"), std::string::npos) << help;
  for (const ResultColumn& c : result_columns()) {
    if (*c.table == '\0') continue;
    // "  <heading>  <description>" on one line of the help.
    const std::regex line("\\n  " + std::string(c.table) + " +([^\\n]*)\\n");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(help, m, line)) << c.table << "\n" << help;
    EXPECT_EQ(m[1].str().rfind(c.description, 0), 0u) << m[1];
  }
}

// The help names every heading of the table eval prints (its first line), and nothing else.
TEST(ResultColumns, EvalTableHeadingsAreTheTableColumns) {
  const std::string out = output_of(
      "'" + test::cli_path() + "' eval --scene simple --trials 1 --demos 2 --approaches sync --threads 1 2>/dev/null");
  const std::string header = out.substr(0, out.find('\n'));
  std::set<std::string> headings;
  const std::regex word("[a-z_0-9]+");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), word); it != std::sregex_iterator(); ++it)
    headings.insert(it->str());
  std::set<std::string> described;
  for (const ResultColumn& c : result_columns())
    if (*c.table != '\0') described.insert(c.table);
  EXPECT_EQ(headings, described) << header;
  EXPECT_NE(out.find(result_columns_text()), std::string::npos) << out;  // the legend under the table
}

}  // namespace
}  // namespace seqsync::eval
