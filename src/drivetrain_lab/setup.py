from setuptools import find_packages, setup

package_name = "drivetrain_lab"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="drivetrain-twin maintainers",
    maintainer_email="maintainers@drivetrain-twin.dev",
    description="The drivetrain-twin lab: graph processes, CLI-equivalent parameter requests, signatures, "
                "detector calibration and evaluation, bag recording.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["set_parameters = drivetrain_lab.parameter_client:main",
                                      "calibrate_detector = drivetrain_lab.calibration:main",
                                      "evaluate_detector = drivetrain_lab.evaluation:main",
                                      "record_bags = drivetrain_lab.bag_recording:main"]},
)
