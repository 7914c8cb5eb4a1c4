#include "output/trajectory_files.hpp"

#include <fmt/format.h>

#include <map>

namespace dhgen {
namespace {

std::string joint_name(const Trajectory& tr, int b) {
  return std::to_string(tr.selection.joints[b] + 1);
}

/// 1-based column numbers of a table, by name.
std::map<std::string, int> column_numbers(const std::vector<std::string>& columns) {
  std::map<std::string, int> out;
  for (std::size_t i = 0; i < columns.size(); ++i) out[columns[i]] = static_cast<int>(i) + 1;
  return out;
}

std::string header(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  return "set datafile separator ','\nset grid\nset key below\n" +
         fmt::format("set title {}\nset xlabel {}\nset ylabel {}\n", gnuplot_string(title),
                     gnuplot_string(xlabel), gnuplot_string(ylabel));
}

/// `plot` of columns (prefix + joint) against t, one curve per moving joint.
std::string joint_curves(const Trajectory& tr, const std::map<std::string, int>& col,
                         const std::string& csv,
                         const std::vector<std::pair<std::string, std::string>>& series) {
  std::string plot;
  for (int b = 0; b < tr.q.rows(); ++b)
    for (const auto& [prefix, label] : series) {
      plot += plot.empty() ? "plot " : ", ";
      plot += fmt::format("{} using 1:{} with lines lw 2 title {}", gnuplot_string(csv),
                          col.at(prefix + joint_name(tr, b)),
                          gnuplot_string(label + " " + joint_name(tr, b)));
    }
  return plot + "\n";
}

}  // namespace

std::vector<std::string> trajectory_columns(const Trajectory& tr) {
  std::vector<std::string> columns = {"t"};
  for (const char* prefix : {"u_", "ud_", "udd_"})
    for (int axis : tr.axes) columns.push_back(std::string(prefix) + axis_name(axis));
  for (const char* prefix : {"q", "qd", "qdd", "tau_static", "tau_inertial", "tau", "p"})
    for (int b = 0; b < static_cast<int>(tr.selection.joints.size()); ++b)
      columns.push_back(prefix + joint_name(tr, b));
  for (const char* c : {"P", "E_cumulative", "kappa_r", "kappa_a_r"}) columns.push_back(c);
  return columns;
}

CsvTable trajectory_table(const Trajectory& tr, PowerModel power) {
  CsvTable table(trajectory_columns(tr));
  const Eigen::MatrixXd p = joint_power(tr.tau, tr.qd, power);
  const Eigen::VectorXd P = p.colwise().sum().transpose();
  const Eigen::VectorXd E = cumulative_integral(P, tr.step());
  for (int i = 0; i <= tr.samples(); ++i) {
    table.row().add(tr.t[i]);
    for (const Eigen::MatrixXd* m : {&tr.u, &tr.ud, &tr.udd, &tr.q, &tr.qd, &tr.qdd, &tr.tau_static,
                                     &tr.tau_inertial, &tr.tau, &p})
      for (int r = 0; r < m->rows(); ++r) table.add((*m)(r, i));
    table.add(P[i]).add(E[i]).add(tr.kappa_r[i]).add(tr.kappa_a_r[i]);
  }
  return table;
}

std::vector<Figure> trajectory_figures(const Trajectory& tr, const std::string& csv,
                                       const std::string& title, const std::string& prefix) {
  const auto col = column_numbers(trajectory_columns(tr));
  std::vector<Figure> out;
  out.push_back(
      {prefix + "velocities", header(title + ": joint velocities", "t (s)", "qd (rad/s or m/s)") +
                                  joint_curves(tr, col, csv, {{"qd", "qd"}})});
  out.push_back({prefix + "accelerations",
                 header(title + ": joint accelerations", "t (s)", "qdd (rad/s² or m/s²)") +
                     joint_curves(tr, col, csv, {{"qdd", "qdd"}})});
  out.push_back(
      {prefix + "torques", header(title + ": torque split", "t (s)", "torque (N m or N)") +
                               joint_curves(tr, col, csv,
                                            {{"tau_static", "static g"},
                                             {"tau_inertial", "inertial M qdd + C qd"},
                                             {"tau", "total τ"}})});
  out.push_back({prefix + "power", header(title + ": power", "t (s)", "power (W)") +
                                       joint_curves(tr, col, csv, {{"p", "joint"}})});
  out.back().script.pop_back();
  out.back().script +=
      fmt::format(", {} using 1:{} with lines lw 2 dt 2 lc rgb 'black' title 'total P'\n",
                  gnuplot_string(csv), col.at("P"));
  out.push_back(
      {prefix + "energy", header(title + ": cumulative energy", "t (s)", "E (J)") +
                              fmt::format("plot {} using 1:{} with lines lw 2 title 'E(t)'\n",
                                          gnuplot_string(csv), col.at("E_cumulative"))});
  for (Figure& f : out) f.data = {csv};
  return out;
}

CsvTable placement_table(const PlacementSweep& sweep) {
  const int k =
      sweep.cheapest ? static_cast<int>(sweep.results[*sweep.cheapest].energy.E_joint.size()) : 0;
  std::vector<std::string> columns = {"index", "a", "b", "heading", "ok", "E"};
  for (int j = 0; j < k; ++j) columns.push_back("E_joint" + std::to_string(j + 1));
  for (const char* c :
       {"kappa_r_mean", "omega_mean", "kappa_r_middle", "static_torque_middle", "error"})
    columns.push_back(c);
  CsvTable table(columns);
  for (std::size_t i = 0; i < sweep.results.size(); ++i) {
    const PlacementResult& r = sweep.results[i];
    table.row()
        .add(static_cast<double>(i))
        .add(r.placement.anchor.x())
        .add(r.placement.anchor.y())
        .add(r.placement.heading)
        .add(r.ok);
    if (r.ok) {
      table.add(r.energy.E);
      for (int j = 0; j < k; ++j) table.add(r.energy.E_joint[j]);
      table.add(r.energy.kappa_r_mean)
          .add(r.energy.omega_mean)
          .add(r.kappa_r_middle)
          .add(r.static_torque_middle)
          .add(std::string());
      continue;
    }
    for (int c = 0; c < k + 5; ++c) table.add(std::string("NA"));
    // The reason, as one CSV cell: no commas, quotes or newlines.
    std::string reason = r.error;
    for (char& ch : reason)
      if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ch == ',' ? ';' : ' ';
    table.add(reason);
  }
  return table;
}

std::vector<Figure> placement_figures(const PlacementSweep& sweep, const std::string& csv,
                                      const std::string& title, const std::string& axis_a,
                                      const std::string& axis_b) {
  const auto col = column_numbers(placement_table(sweep).columns());
  const std::string data = gnuplot_string(csv);
  const std::string common = "set datafile separator ','\nset datafile missing 'NA'\nset grid\n";
  std::vector<Figure> out;
  const std::string ok = fmt::format("${}", col.at("ok"));
  out.push_back(
      {"energy_map",
       common +
           fmt::format("set title {}\nset xlabel {}\nset ylabel {}\nset size ratio -1\n"
                       "set cblabel 'E (J)'\nset palette rgb 33,13,10\nset key below\n"
                       "set label 'base' at 0,0 point pt 6 ps 2 offset 1,0\n",
                       gnuplot_string(title + ": energy by placement (chord midpoints)"),
                       gnuplot_string(axis_a + " (m)"), gnuplot_string(axis_b + " (m)")) +
           fmt::format(
               "plot {0} using ({1} == 1 ? $2 : 1/0):3:{2} with points pt 7 ps 1.2 palette "
               "title 'placement (colour: E)', {0} using ({1} == 0 ? $2 : 1/0):3 with points pt 2 "
               "lc rgb 'gray60' title 'cannot be run'\n",
               data, ok, col.at("E")),
       {csv},
       900,
       800});
  const auto scatter = [&](const std::string& name, const std::string& column,
                           const std::string& label) {
    return Figure{
        name,
        common + fmt::format("set title {}\nset xlabel {}\nset ylabel 'E (J)'\nset key off\n"
                             "plot {} using {}:{} with points pt 7 ps 0.8\n",
                             gnuplot_string(title + ": E against " + label), gnuplot_string(label),
                             data, col.at(column), col.at("E")),
        {csv}};
  };
  out.push_back(
      scatter("energy_vs_kappa_r", "kappa_r_middle", "kappa_r at the middle of the task"));
  out.push_back(scatter("energy_vs_static_torque", "static_torque_middle",
                        "|g(q)| at the middle of the task (N m)"));
  return out;
}

}  // namespace dhgen
