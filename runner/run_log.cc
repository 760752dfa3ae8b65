#include "runner/run_log.h"

#include <algorithm>
#include <cassert>
#include <cstdio>
#include <limits>

namespace nanoteleop::runner {
namespace {

void AppendFormatted(std::string& out, const char* format, double value) {
  char buffer[40];
  const int n = std::snprintf(buffer, sizeof buffer, format, value);
  out.append(buffer, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof buffer) - 1)));
}

}  // namespace

RunLog::RunLog(std::span<const LogColumn> columns)
    : columns_(columns.begin(), columns.end()), values_(columns.size()) {}

std::optional<std::size_t> RunLog::Find(std::string_view name) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].name == name) return c;
  }
  return std::nullopt;
}

void RunLog::Reserve(std::size_t rows) {
  const std::size_t stored = rows_ - first_stored_row_;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    ColumnValues& v = values_[c];
    switch (columns_[c].kind) {
      case LogColumnKind::kText:
        v.codes.reserve(stored + rows);
        break;
      case LogColumnKind::kOptionalReal:
        v.present.reserve(stored + rows);
        v.numbers.reserve(stored + rows);
        break;
      default:
        v.numbers.reserve(stored + rows);
    }
  }
}

void RunLog::DropStoredRows() {
  for (ColumnValues& v : values_) {
    v.numbers.clear();
    v.present.clear();
    v.codes.clear();
  }
  first_stored_row_ = rows_;
}

void RunLog::RowAppender::Next() {
  if (++column_ == log_->columns_.size()) ++log_->rows_;
}

RunLog::RowAppender& RunLog::RowAppender::Integer(long long value) {
  assert(log_->columns_[column_].kind == LogColumnKind::kInteger);
  log_->values_[column_].numbers.push_back(static_cast<double>(value));
  Next();
  return *this;
}

RunLog::RowAppender& RunLog::RowAppender::Real(double value) {
  assert(log_->columns_[column_].kind == LogColumnKind::kReal ||
         log_->columns_[column_].kind == LogColumnKind::kExactReal);
  log_->values_[column_].numbers.push_back(value);
  Next();
  return *this;
}

RunLog::RowAppender& RunLog::RowAppender::Text(std::string_view value) {
  assert(log_->columns_[column_].kind == LogColumnKind::kText);
  ColumnValues& v = log_->values_[column_];
  const auto index = static_cast<std::size_t>(std::find(v.labels.begin(), v.labels.end(), value) - v.labels.begin());
  if (index == v.labels.size()) v.labels.emplace_back(value);
  v.codes.push_back(static_cast<std::uint32_t>(index));
  Next();
  return *this;
}

RunLog::RowAppender& RunLog::RowAppender::Optional(const std::optional<double>& value) {
  assert(log_->columns_[column_].kind == LogColumnKind::kOptionalReal);
  ColumnValues& v = log_->values_[column_];
  v.numbers.push_back(value.value_or(std::numeric_limits<double>::quiet_NaN()));
  v.present.push_back(value ? 1 : 0);
  Next();
  return *this;
}

std::optional<std::span<const double>> RunLog::Numbers(std::string_view name) const {
  const auto column = Find(name);
  if (!column || columns_[*column].kind == LogColumnKind::kText) return std::nullopt;
  return std::span<const double>(values_[*column].numbers);
}

std::string_view RunLog::Text(std::size_t column, std::size_t row) const {
  const ColumnValues& v = values_[column];
  return v.labels[v.codes[Stored(row)]];
}

bool RunLog::Present(std::size_t column, std::size_t row) const {
  return columns_[column].kind != LogColumnKind::kOptionalReal || values_[column].present[Stored(row)] != 0;
}

std::string RunLog::Header() const {
  std::string header;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c > 0) header.push_back(',');
    header.append(columns_[c].name);
  }
  return header;
}

void RunLog::AppendField(std::string& out, std::size_t column, std::size_t row) const {
  const ColumnValues& v = values_[column];
  const std::size_t i = Stored(row);
  switch (columns_[column].kind) {
    case LogColumnKind::kInteger: {
      char buffer[24];
      const int n = std::snprintf(buffer, sizeof buffer, "%lld", static_cast<long long>(v.numbers[i]));
      out.append(buffer, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof buffer) - 1)));
      break;
    }
    case LogColumnKind::kReal:
      AppendFormatted(out, "%.12g", v.numbers[i]);
      break;
    case LogColumnKind::kExactReal:
      AppendFormatted(out, "%.17g", v.numbers[i]);
      break;
    case LogColumnKind::kText:
      out.append(v.labels[v.codes[i]]);
      break;
    case LogColumnKind::kOptionalReal:
      if (v.present[i] != 0) AppendFormatted(out, "%.12g", v.numbers[i]);
      break;
  }
}

void RunLog::AppendLine(std::string& out, std::size_t row) const {
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (c > 0) out.push_back(',');
    AppendField(out, c, row);
  }
  out.push_back('\n');
}

}  // namespace nanoteleop::runner
