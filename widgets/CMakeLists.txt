# Qt views and editors on top of the core; the solver thread adapter.
set(CMAKE_AUTOMOC ON)
add_library(maxload_widgets STATIC
    SolverRunner.cpp
    SweepPanel.cpp
    LoadHistoryChart.cpp
    MainWindow.cpp
    ResultCharts.cpp
    TimeCursor.cpp
    PresentationView.cpp
    AnimationExport.cpp
    RunsPanel.cpp
    WhyPanel.cpp
    SceneEditor.cpp
    ChartExport.cpp
    ChartAspect.cpp
    BaseEditor.cpp
    RobotView.cpp
    JointTable.cpp
    ObstacleTable.cpp
    TableChartEditor.cpp
    MotorEditor.cpp
    TaskEditor.cpp
    RedundancyEditor.cpp
    LinksEditor.cpp
    Icons.cpp
    SceneDocument.cpp
    UrdfImportDialog.cpp
)
# resources/maxload.qrc: the bundled scenes (File > Open Example) and the icons; MainWindow calls
# Q_INIT_RESOURCE, as a static library must
qt_add_resources(MAXLOAD_RESOURCES ${PROJECT_SOURCE_DIR}/resources/maxload.qrc)
target_sources(maxload_widgets PRIVATE ${MAXLOAD_RESOURCES})
target_include_directories(maxload_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(maxload_widgets PUBLIC maxload_core Qt6::Widgets Qt6::Charts Qt6::Svg
                                              Qt6::3DCore Qt6::3DRender Qt6::3DExtras)
