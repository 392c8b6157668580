# settings: files of this area of the ui (target_sources on lapsurgie_ui).
# The settings dialog edits the configuration document with nlohmann_json
# (reached through lapsurgie::core's public link).
target_sources(lapsurgie_ui PRIVATE
  include/lapsurgie/ui/settings_dialog.hpp
  src/settings_dialog.cpp
  src/settings_fields.hpp
  src/settings_fields.cpp
  src/settings_field_table.cpp
)
