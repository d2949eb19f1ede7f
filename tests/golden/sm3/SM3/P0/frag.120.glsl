#version 120
#extension GL_ARB_shader_texture_lod : require

uniform float lantern_upper_left;
#define lantern_ddy(x) (dFdy(x) * (lantern_upper_left != 0.0 ? 1.0 : -1.0))
uniform vec4 Globals[14];
uniform sampler2D heightSampler;

varying vec3 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec2 v_TEXCOORD2;
int lightCount;

void main()
{
    lightCount = int(Globals[12].x);
    vec3 _243 = normalize(v_TEXCOORD1);
    vec4 _391;
    _391 = vec4(0.0, 0.0, 0.0, 1.0);
    for (int _390 = 0; _390 < lightCount; )
    {
        vec3 _256 = Globals[_390 * 1 + 4].xyz - v_TEXCOORD0;
        vec3 _276 = _391.xyz + ((Globals[_390 * 1 + 8].xyz * clamp(dot(_243, normalize(_256)), 0.0, 1.0)) * (1.0 / (1.0 + dot(_256, _256))));
        vec4 _371 = _391;
        _371.x = _276.x;
        _371.y = _276.y;
        _371.z = _276.z;
        _391 = _371;
        _390++;
        continue;
    }
    vec3 _317 = _391.xyz + (texture2D(heightSampler, vec3(v_TEXCOORD2, 0.0).xy, 1.0).xyz * length(vec2(dFdx(v_TEXCOORD2.x), lantern_ddy(v_TEXCOORD2.y))));
    vec4 _379 = _391;
    _379.x = _317.x;
    _379.y = _317.y;
    _379.z = _317.z;
    vec3 _344 = _379.xyz + (texture2DLod(heightSampler, v_TEXCOORD2, 2.0).xyz * 0.100000001490116119384765625);
    vec4 _385 = _379;
    _385.x = _344.x;
    _385.y = _344.y;
    _385.z = _344.z;
    gl_FragData[0] = _385;
}

