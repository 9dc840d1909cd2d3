#pragma once
/// @file The CLI options of a request schema (dodeca/api/schema.hpp): one option per field,
/// `--x-y` for field x_y with its aliases, a flag for a yes/no field, and help text with the unit,
/// the default and the allowed values from the schema. Values are read as text and parsed by the
/// schema, so the CLI checks them as Python and HTTP do, naming the flag.

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "dodeca/api/schema.hpp"

namespace dodeca::cli {

template <class R>
class SchemaOptions {
 public:
  /// Adds the schema's options to `cmd`: one per spelling, so that errors name the one typed.
  void add(CLI::App* cmd, const api::Schema<R>& schema) {
    schema_ = &schema;
    R defaults{};
    const nlohmann::json d = schema.defaults();
    for (const api::Field<R>& f : schema.fields) {
      const api::FieldInfo& i = f.info;
      const std::string flag = api::cli_flag(i.name);
      std::string help = i.doc;
      if (!i.choices.empty()) {
        help += ": ";
        for (std::size_t k = 0; k < i.choices.size(); ++k) help += (k ? " | " : "") + i.choices[k];
      }
      const bool yes_no = api::is_flag(f.in(defaults));
      if (!yes_no) {
        help += " (default " + api::default_text(i, d[i.name]);
        if (i.range && i.choices.empty()) help += "; " + api::range_text(*i.range);
        help += ")";
      }
      std::vector<std::string> spellings{flag};
      for (const std::string& a : i.aliases) spellings.push_back(api::cli_flag(a));
      for (const std::string& spelling : spellings) {
        auto slot = std::make_unique<Slot>();
        slot->field = &f;
        slot->spelling = spelling;
        const std::string text = spelling == flag ? help : "the older spelling of " + flag;
        if (yes_no) {
          // --x-y sets it, --no-x-y clears it (the only form of a field that is on by default).
          const std::string names = spelling == flag ? spelling + ",!--no-" + flag.substr(2) : spelling;
          slot->option = cmd->add_flag(names, slot->flag, text);
        } else if (api::is_list(f.in(defaults))) {
          // Repeatable, and each value may itself be a comma-separated list.
          slot->option = cmd->add_option(spelling, slot->items, text)->type_name(api::value_placeholder(f.in(defaults)));
        } else {
          slot->option = cmd->add_option(spelling, slot->text, text)->type_name(api::value_placeholder(f.in(defaults)));
        }
        slots_.push_back(std::move(slot));
      }
    }
  }

  /// Writes the options given on the command line into `r` (the others keep r's values), then
  /// runs the schema's finish step. @throws InputError naming the flag as it was typed.
  void apply(R& r) const {
    std::vector<std::string> given;
    for (const auto& s : slots_) {
      if (s->option->count() == 0) continue;
      given.push_back(s->field->info.name);
      if (api::is_flag(s->field->in(r))) {
        api::set_from_json(s->field->in(r), s->field->info, nlohmann::json(s->flag), s->spelling);
      } else if (api::is_list(s->field->in(r))) {
        std::string joined;
        for (const std::string& item : s->items) joined += (joined.empty() ? "" : ",") + item;
        api::set_from_text(s->field->in(r), s->field->info, joined, s->spelling);
      } else {
        api::set_from_text(s->field->in(r), s->field->info, s->text, s->spelling);
      }
    }
    if (schema_) schema_->finished(r, given);
  }

 private:
  struct Slot {
    const api::Field<R>* field = nullptr;
    std::string spelling;  ///< the flag of this option: the field's, or an older alias
    CLI::Option* option = nullptr;
    std::string text;
    std::vector<std::string> items;  ///< a list field: every value given
    bool flag = false;
  };
  const api::Schema<R>* schema_ = nullptr;
  std::vector<std::unique_ptr<Slot>> slots_;
};

}  // namespace dodeca::cli
