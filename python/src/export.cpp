// dodeca.export: flight-stack and tool files (api::export_config, as `dodeca export`).

#include "common.hpp"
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

  m.def(
      "export",
      [](const Configuration& c, const std::string& format, std::optional<std::string> path,
         const std::string& allocation, const std::string& precision) {
        api::ExportReport r = [&] {
          py::gil_scoped_release release;
          api::ExportReport out = api::export_config(c, {format, allocation, precision});
          if (path) api::write_export(out, *path);
          return out;
        }();
        nlohmann::json j = api::to_json(r, path.value_or(""));
        return Export{std::move(r), std::move(j)};
      },
      py::arg("cfg"), py::arg("format"), py::arg("path") = py::none(), py::kw_only(), py::arg("allocation") = "pinv",
      py::arg("precision") = "float",
      paragraphs({"Exports `cfg` as `dodeca export` does, writing the file to `path` when given (the text is in "
                  "the result either way; a directory format such as c writes its files into the directory "
                  "`path`, and `files` holds them).",
                  doc::export_,
                  parameters({{"format", doc::export__ExportRequest__format},
                              {"allocation", doc::export__ExportRequest__allocation},
                              {"precision", doc::export__ExportRequest__precision}}),
                  doc::export__export_config, doc::export__write_export})
          .c_str());
}

}  // namespace dodeca::python
