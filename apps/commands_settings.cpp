// `catlas settings`: prints the table of user settings (docs/settings.md).
#include <iostream>
#include <memory>

#include "catlas/settings.hpp"
#include "cli.hpp"

namespace catlas::cli {

Command add_settings_command(CLI::App& parent) {
  auto* app = parent.add_subcommand(
      "settings",
      "Print the table of user settings: each one's scenario key, option, "
      "Python keyword, range, default and meaning (docs/settings.md)");
  auto json = std::make_shared<bool>(false);
  app->add_flag("--json", *json,
                "Print the table as JSON, one object per setting");
  return {app, [json] {
            if (*json) {
              nlohmann::json out = nlohmann::json::array();
              for (const SettingRecord& r : user_settings())
                out.push_back(setting_to_json(r));
              std::cout << out.dump(2) << "\n";
            } else {
              std::cout << settings_markdown();
            }
            return kExitOk;
          }};
}

}  // namespace catlas::cli
