// dodeca.export: flight-stack and tool files (api::export_config, as `dodeca export`).

#include "common.hpp"
#include "schema_arguments.hpp"
#include "dodeca/api/export.hpp"

namespace dodeca::python {

using Export = Result<api::ExportReport>;

void expose_export(py::module_& m) {
  m.def("export_formats", &api::export_formats, doc::export__export_formats);
  m.def("directory_export_formats", &api::directory_export_formats, doc::export__directory_export_formats);

  py::class_<Export> cls(m, "Export", doc::export_);
  cls.def_property_readonly(
         "text", [](const Export& r) { return r.report.text; }, doc::export__ExportReport__text)
      .def_property_readonly(
          "filename", [](const Export& r) { return r.report.filename; }, doc::export__ExportReport__filename)
      .def_property_readonly(
          "files",
          [](const Export& r) {
            py::dict d;
            for (const api::ExportFile& f : r.report.files) d[py::str(f.filename)] = f.text;
            return d;
          },
          "Directory formats (c): {file name: text} of every file written into the directory; empty otherwise.");
  for (const char* key : {"name", "format", "file", "bytes", "dof", "modules", "validation", "warnings"})
    json_attribute(cls, key, {key}, "The key of `dodeca export --json` of that name.");
  json_dict(cls, doc::export__to_json);
  cls.def("__repr__", [](const Export& r) {
    return "<dodeca.Export '" + r.report.name + "' " + r.report.format + ", " + std::to_string(r.report.text.size()) +
           " bytes>";
  });

  // Every option from api::export_schema(); the file to write is this function's own.
  static const std::vector<std::string> kPositional{"format", "path"};
  static const std::vector<OwnArgument> kOwn{
      {"path", "write the file there (a directory format such as c: its files into that directory)"}};
  py::options options;
  options.disable_function_signatures();  // the docstring's first line is the schema's signature
  m.def(
      "export",
      [](const Configuration& c, const py::args& args, const py::kwargs& kwargs) {
        api::ExportRequest q;
        std::map<std::string, py::object> own;
        read_arguments(q, api::export_schema(), "export", kPositional, args, kwargs, kOwn, own);
        if (q.format.empty()) throw py::type_error("export() missing required argument: 'format'");
        const auto it = own.find("path");
        const std::optional<std::string> path =
            it == own.end() || it->second.is_none() ? std::nullopt : std::optional<std::string>(py::str(it->second));
        api::ExportReport r = [&] {
          py::gil_scoped_release release;
          try {
            api::ExportReport out = api::export_config(c, q);
            if (path) api::write_export(out, *path);
            return out;
          } catch (const InputError& e) {
            throw InputError(api::respelled(e.what(), api::FrontEnd::kPython));  // name the keyword
          }
        }();
        nlohmann::json j = api::to_json(r, path.value_or(""));
        return Export{std::move(r), std::move(j)};
      },
      py::arg("cfg"),
      paragraphs({schema_docstring(api::export_schema(), "export", kPositional, kOwn),
                  "Exports `cfg` as `dodeca export` does, writing the file to `path` when given (the text is in "
                  "the result either way; a directory format such as c writes its files into the directory "
                  "`path`, and `files` holds them).",
                  doc::export_, doc::export__export_config, doc::export__write_export})
          .c_str());
}

}  // namespace dodeca::python
